# tests of sim/: one auriga_add_test per suite
