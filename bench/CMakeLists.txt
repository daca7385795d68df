# ctest reaches a folder's tests only through folders that enable testing (bench/daemon has a smoke test).
if(GAZED_BUILD_TESTS)
  enable_testing()
endif()
gazed_add_subfolders()
