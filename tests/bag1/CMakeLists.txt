# ROS 1 bag tests. test_bag1_bags writes bags with Debian's python3-rosbag through bag_tool.py
# (skipped with a message when /usr/bin/python3 or its rosbag module is missing).
imuwb_add_test(NAME test_bag1_msgdef SOURCES test_msgdef.cpp test_mapping.cpp
               LIBS imuwb_bag1 LABEL bag1)
target_include_directories(test_bag1_msgdef PRIVATE ${CMAKE_SOURCE_DIR}/core/src/bag1)
imuwb_add_test(NAME test_bag1_bags
               SOURCES test_shared_bags.cpp test_python_bags.cpp test_roundtrip.cpp
                       test_corrupt.cpp bag_test_util.cpp
               LIBS imuwb_bag1 LABEL bag1)

# These files keep helpers of the same names as their neighbours' in their anonymous namespaces:
# each is its own translation unit in a unity build (cmake/ImuwbPch.cmake).
set_source_files_properties(test_mapping.cpp test_python_bags.cpp test_roundtrip.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
