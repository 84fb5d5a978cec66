# master/: NEAT and the sweep dispatcher (issues 3 and 4).
