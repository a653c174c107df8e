# tests/lib/: what tests of several areas share: proc.sh (process
# bookkeeping of the shell drivers), tw_test.h, and tw_threadstop (hangs one
# thread of a running process through ptrace; tests only, never installed).
add_executable(tw_threadstop tw_threadstop.c)
target_link_libraries(tw_threadstop PRIVATE tiltwin_base)
