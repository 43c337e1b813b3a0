# Build the C++ OMPL driver against the system OMPL (Debian: apt-get install libompl-dev).
# pkg-config's flags for Debian's OMPL 1.5.2 carry -std=c++14 (overridden below), a broken
# `-L_link_dirs-NOTFOUND` and Boost .so paths that only the -dev packages install; the driver
# uses no Boost symbols itself (libompl.so pulls in its own), so only existing files are kept.
CXX ?= g++
CXXFLAGS ?= -O2 -Wall -Wextra
OMPL_CFLAGS := $(shell pkg-config --cflags ompl)
OMPL_RAW := $(shell pkg-config --libs ompl)
OMPL_LIBS := $(filter -l%,$(OMPL_RAW)) $(wildcard $(filter /%,$(OMPL_RAW)))

driver: driver.cpp footprint.hpp reeds_shepp.hpp
	$(CXX) $(OMPL_CFLAGS) $(CXXFLAGS) -std=c++17 -o $@ $< $(OMPL_LIBS)

clean:
	rm -f driver

.PHONY: clean
