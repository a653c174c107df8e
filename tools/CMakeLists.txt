# tools/: command-line programs over the libraries below (tiltwin-calc, tiltwin-score).
add_subdirectory(calc)
add_subdirectory(score)
