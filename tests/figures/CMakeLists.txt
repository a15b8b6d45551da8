# Figure scripts (apps/figures/*.py) on synthetic run files; needs /usr/bin/python3 with h5py,
# numpy and matplotlib.
add_test(NAME figure_scripts
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_figures.py ${CMAKE_SOURCE_DIR})
