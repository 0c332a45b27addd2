#pragma once
// The search tree exported with a plan (`hexplan plan --tree`, `?tree=1`), in columns.
#include "io/codec_util.h"
#include "plan/plan.h"

#include <vector>

namespace hexplan::io {

json tree_to_json(const std::vector<TreeNodeRecord>& tree);
std::vector<TreeNodeRecord> tree_from_json(const json& j, const std::string& field = "tree");

}  // namespace hexplan::io
