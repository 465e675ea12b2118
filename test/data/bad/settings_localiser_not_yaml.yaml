# refused: not valid YAML (an unclosed flow sequence)
detector: {family: tag36h11, decimation: [1.0, 2.0
