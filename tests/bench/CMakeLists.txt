# tests of bench/: one auriga_add_test per suite
