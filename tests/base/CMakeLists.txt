# tests/base: the shared readers of base/ (the quantity reader of input files).
tiltwin_unit_test(test_quantity test_quantity.c tiltwin_base)
