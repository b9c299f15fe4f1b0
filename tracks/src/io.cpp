// Road files and exports (written below).
#include "auriga/tracks/io.hpp"
