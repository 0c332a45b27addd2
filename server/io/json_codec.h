#pragma once
// JSON adapters for the planner's values, one codec per concept: maps (map_codec.h),
// robots (robot_codec.h), parameters and registries (params_codec.h), broken legs and
// faults (fault_codec.h), plans with their gait chart (plan_codec.h) and search trees
// (tree_codec.h), over the shared field readers and InputError of codec_util.h. Every
// reader checks types, finiteness and ranges, and reports the first problem as an
// InputError whose message names the field (e.g. "map.points[3][0]: must be a finite number").
#include "io/codec_util.h"
#include "io/fault_codec.h"
#include "io/map_codec.h"
#include "io/params_codec.h"
#include "io/plan_codec.h"
#include "io/robot_codec.h"
#include "io/tree_codec.h"
