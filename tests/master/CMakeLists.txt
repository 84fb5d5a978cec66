# Tests of master/ (NEAT and the sweep dispatcher).
