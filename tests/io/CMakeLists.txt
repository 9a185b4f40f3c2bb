imuwb_add_test(NAME test_io_open SOURCES test_open.cpp LIBS imuwb_io LABEL io)
imuwb_add_test(NAME test_io_column_cache SOURCES test_column_cache.cpp LIBS imuwb_io LABEL io)
