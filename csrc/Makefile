# Standalone build and test of the C core (no Python involved).
#   make -C csrc check     builds and runs the C validation programs
CC ?= cc
CFLAGS ?= -std=c99 -O2 -Wall -Wextra -pedantic -fno-fast-math
LDLIBS = -lm
CORE = ws_geometry.c ws_field.c ws_orbit.c ws_roots.c ws_ode.c ws_traj.c ws_periodic.c \
       ws_spline.c ws_profile.c ws_yaw.c ws_dims.c
BUILD ?= ./build

all: $(BUILD)/t_wheelset $(BUILD)/t_ode $(BUILD)/t_profile $(BUILD)/t_yaw $(BUILD)/t_dims

$(BUILD):
	mkdir -p $(BUILD)

$(BUILD)/t_wheelset: t_wheelset.c $(CORE) $(wildcard *.h) | $(BUILD)
	$(CC) $(CFLAGS) -o $@ t_wheelset.c $(CORE) $(LDLIBS)

$(BUILD)/t_ode: t_ode.c $(CORE) $(wildcard *.h) | $(BUILD)
	$(CC) $(CFLAGS) -o $@ t_ode.c $(CORE) $(LDLIBS)

$(BUILD)/t_profile: t_profile.c $(CORE) $(wildcard *.h) | $(BUILD)
	$(CC) $(CFLAGS) -o $@ t_profile.c $(CORE) $(LDLIBS)

$(BUILD)/t_yaw: t_yaw.c $(CORE) $(wildcard *.h) | $(BUILD)
	$(CC) $(CFLAGS) -o $@ t_yaw.c $(CORE) $(LDLIBS)

$(BUILD)/t_dims: t_dims.c ws_dims.c ws_dims.h ws_status.h t_check.h | $(BUILD)
	$(CC) $(CFLAGS) -o $@ t_dims.c ws_dims.c $(LDLIBS)

$(BUILD)/bench_wheelset: bench_wheelset.c $(CORE) $(wildcard *.h) | $(BUILD)
	$(CC) $(CFLAGS) -o $@ bench_wheelset.c $(CORE) $(LDLIBS)

check: all
	$(BUILD)/t_ode
	$(BUILD)/t_wheelset
	$(BUILD)/t_profile
	$(BUILD)/t_yaw
	$(BUILD)/t_dims

bench: $(BUILD)/bench_wheelset
	$(BUILD)/bench_wheelset

clean:
	rm -rf $(BUILD)

.PHONY: all check bench clean
