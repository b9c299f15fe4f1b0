# tests of render/: one auriga_add_test per suite
