#pragma once
// A small, strict command-line reader: `--name value` or `--name=value`, repeatable
// options, and positionals. Unknown options are errors that name the option.
#include "io/json_codec.h"

#include <map>
#include <set>
#include <string>
#include <vector>

namespace hexplan::cli {

class Args {
public:
  // `flags` take no value; `options` take one; anything else starting with "--" is an error.
  Args(const std::vector<std::string>& argv, const std::set<std::string>& options,
       const std::set<std::string>& flags = {});

  bool has(const std::string& name) const { return values_.count(name) > 0 || flags_.count(name) > 0; }
  std::string get(const std::string& name, const std::string& fallback = "") const;
  const std::vector<std::string>& all(const std::string& name) const;
  const std::vector<std::string>& positionals() const { return positionals_; }
  // Whole number / number with range checks; InputError naming the option.
  long long get_int(const std::string& name, long long fallback, long long lo, long long hi) const;
  std::uint64_t get_seed(const std::string& name, std::uint64_t fallback) const;

private:
  std::map<std::string, std::vector<std::string>> values_;
  std::set<std::string> flags_;
  std::vector<std::string> positionals_;
};

// "a,b,,c" -> {"a", "b", "c"} (empty items dropped).
std::vector<std::string> split_list(const std::string& s);

// Applies `--set name=value` items to params (InputError on unknown names or bad values).
void apply_sets(Params& params, const std::vector<std::string>& sets);

}  // namespace hexplan::cli
