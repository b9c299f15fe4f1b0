# tests of stack/: one auriga_add_test per suite
