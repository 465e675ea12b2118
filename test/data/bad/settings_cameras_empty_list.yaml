# refused: at least one camera
cameras: []
