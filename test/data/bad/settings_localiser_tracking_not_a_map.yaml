# refused: tracking is a map of fields
tracking: 1.0
