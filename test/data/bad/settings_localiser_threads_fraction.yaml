# refused: a thread count is a whole number
detector:
  threads: 2.5
