# tests/score: tiltwin-score's library on shipped scenarios of known outcome.
tiltwin_unit_test(test_score test_score.c tiltwin_score)
target_compile_definitions(test_score PRIVATE TILTWIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
