# refused: lost_after must be finite
lost_after: .nan
