# refused: refine_edges is true or false
detector:
  refine_edges: sometimes
