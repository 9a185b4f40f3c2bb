# matlab: .mat import (matrices, structs, v5, v7.3) and export.
imuwb_add_test(NAME test_matlab SOURCES test_read.cpp test_roundtrip.cpp test_hostile.cpp LIBS imuwb_matlab
               LABEL matlab)
