# tests of sim/: one auriga_add_test per suite
auriga_add_test(archive_test SOURCES archive_test.cpp LIBS auriga::sim_archive LABELS sim)
