compliant_add_test(test_runtime
  SOURCES test_lockfree.cpp test_timing.cpp test_loop.cpp test_reference_source.cpp
  DEPS compliant::runtime
  LABELS unit)
# Own executable: it replaces the global operator new/delete (and malloc/free on glibc) to count the
# allocations of the loop thread only.
compliant_add_test(test_runtime_threaded
  SOURCES test_threaded.cpp
  DEPS compliant::runtime
  LABELS unit)
