avln_add_library(evaluation DEPENDS avln::graph PRIVATE_DEPENDS avln_internal ZLIB::ZLIB)
