# tools/: command-line programs over the libraries below (tiltwin-calc,
# tiltwin-score, tiltwin-topic, tiltwin-campaign).
add_subdirectory(calc)
add_subdirectory(score)
add_subdirectory(topic)
add_subdirectory(campaign)
