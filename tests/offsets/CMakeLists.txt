spacs_add_gtest(offsets_test SOURCES catalog_test.cpp codec_test.cpp geodesy_test.cpp
                LIBS spacs::offsets)
