# Scene files, HDF5/XDMF output and checkpoints (issues 4 and 5) live here; nothing yet.
