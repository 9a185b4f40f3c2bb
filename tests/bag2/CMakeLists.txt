# ROS 2 bags (imuwb_bag2: CDR, MCAP, sqlite db3): one executable, compiled in unity batches.
imuwb_add_test(NAME test_bag2 SOURCES test_cdr.cpp test_mcap.cpp test_db3.cpp test_shared.cpp
               LIBS imuwb_bag2 LABEL bag2)
