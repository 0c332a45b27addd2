#pragma once
// The stored plans the render tests draw (tests/golden/plans/*.json, made by `hexplan plan`
// and kept as files so that planner changes do not move the baselines; see
// tests/golden/README.md).
#include "plan/plan.h"

#include <string>
#include <vector>

namespace hexplan::render::testing {

struct StoredPlan {
  Plan plan;
  std::vector<TreeNodeRecord> tree;  // empty when the file has none
};

// tests/golden/plans/NAME.json, parsed (cached: each file is read once per process).
const StoredPlan& stored_plan(const std::string& name);

}  // namespace hexplan::render::testing
