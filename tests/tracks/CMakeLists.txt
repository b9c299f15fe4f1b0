# tests of tracks/: one auriga_add_test per suite
