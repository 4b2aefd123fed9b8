# cmake -DIN=idl/cort.idl -DOUT=.../cort_unbounded.idl -P unbounded_idl.cmake
# The test-only copy of CORT's messages without string bounds, in module cort_unbounded: a test
# writes with it what no CORT process can (a stream name longer than the IDL's bound), as a
# hostile or broken peer would. Its type names are set to CORT's where it is registered.
file(READ "${IN}" idl)
string(REGEX REPLACE "string<[0-9]+>" "string" idl "${idl}")
string(REPLACE "module cort {" "module cort_unbounded {" idl "${idl}")
file(WRITE "${OUT}" "${idl}")
