# tools/: command-line programs over the libraries below (tiltwin-calc).
add_subdirectory(calc)
