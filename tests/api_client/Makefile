# The example client, built out of tree against an installed libcavplatoon with pkg-config
# (PKG_CONFIG_PATH=<prefix>/lib/pkgconfig), and the system's libsumo (its own SUMO):
#   make -C tests/api_client OUT=/tmp/x      -> /tmp/x/api_client
OUT ?= .
CFLAGS ?= -O2 -Wall -Wextra
SAN ?=
CAVPLATOON_CFLAGS := $(shell pkg-config --cflags cavplatoon)
CAVPLATOON_LIBS := $(shell pkg-config --libs cavplatoon)
CAVPLATOON_LIBDIR := $(shell pkg-config --variable=libdir cavplatoon)

$(OUT)/api_client: $(OUT)/client.o $(OUT)/sumo.o
	$(CXX) $(SAN) -o $@ $^ $(CAVPLATOON_LIBS) -Wl,-rpath,$(CAVPLATOON_LIBDIR) -lsumocpp -lm

$(OUT)/client.o: client.c sumo.h
	$(CC) -std=c11 $(CFLAGS) $(SAN) $(CAVPLATOON_CFLAGS) -c -o $@ client.c

$(OUT)/sumo.o: sumo.cpp sumo.h
	$(CXX) -std=c++17 $(CFLAGS) $(SAN) -I/usr/include -c -o $@ sumo.cpp
