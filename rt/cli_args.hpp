#pragma once
// The command-line reader of every poise program. Every flag takes the form `--name value`,
// `--name` (a switch) or `--name v1 v2 ...` (a list: the values up to the next flag); anything
// unknown, missing or malformed is a ConfigError naming the flag and the reason, which main()
// turns into exit code 2. `--help` (or -h) is always a switch; main() prints its usage and
// exits 0.

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace poise {

// What a program accepts. Repeatable valued flags may appear many times (see all()). Every
// member has an initializer, so a designated initializer may leave any out (-Wextra).
struct CliSpec {
  std::set<std::string> valued = {};    // `--name value`
  std::set<std::string> switches = {};  // `--name`
  std::set<std::string> lists = {};     // `--name v1 v2 ...`: the values up to the next flag
  bool positionals = false;             // bare arguments (not starting with -) are allowed
};

class CliArgs final {
 public:
  CliArgs(int argc, const char* const* argv, const CliSpec& spec);
  // The arguments after the program name or its subcommand (poise-ga's).
  CliArgs(const std::vector<std::string>& args, const CliSpec& spec);

  bool has(const std::string& flag) const;
  bool help() const { return has("--help"); }

  std::string str(const std::string& flag, const std::string& fallback) const;
  std::string required(const std::string& flag) const;
  std::vector<std::string> all(const std::string& flag) const;
  const std::vector<std::string>& positionals() const { return positionals_; }
  // A list flag's values, commas splitting them further, empty items dropped, in order.
  std::vector<std::string> list(const std::string& flag) const;
  // Numbers, each checked to lie within [lo, hi]; the message names flag, value and range.
  double real(const std::string& flag, double fallback, double lo, double hi) const;
  int64_t integer(const std::string& flag, int64_t fallback, int64_t lo, int64_t hi) const;

 private:
  std::multimap<std::string, std::string> values_;
  std::set<std::string> switches_seen_;
  std::vector<std::string> positionals_;
};

// A program's main(): runs `run` and turns what it throws into the documented exit codes, with
// the program's name before the one-line message on stderr (`PROGRAM: FILE: FIELD: REASON`; the
// usage is --help's alone): a ConfigError (bad command line or configuration) is 2, any other
// exception 1. `report` false keeps the message back (an MPI rank other than the first, whose
// message would repeat rank 0's). Start-up only.
int run_program(const char* program, int (*run)(int argc, char** argv), int argc, char** argv,
                bool report = true);

}  // namespace poise
