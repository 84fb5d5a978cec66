# master/: CPPN-NEAT as a pure core over an evaluation seam, then the sweep dispatcher and CLI.
