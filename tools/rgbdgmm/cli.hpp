// Command-line parsing for the rgbdgmm tool: `--name value` and `--name=value`
// options, `--flag` switches, checked against each command's list.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace rgbdgmm_tool {

/// An error the user caused (bad option or value, missing or unreadable
/// input): main prints "rgbdgmm: <message>" and exits with status 2.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct OptionSpec {
    std::string name;  ///< without the leading "--"
    bool takes_value;
};

class Args {
public:
    /// Parses argv[first..argc); throws UsageError on an unknown option, a
    /// missing value, a repeated option or a stray positional argument.
    Args(const std::string& command, int argc, char** argv, int first, const std::vector<OptionSpec>& specs);

    bool has(const std::string& name) const { return values_.count(name) != 0; }
    std::string str(const std::string& name, const std::string& fallback = "") const;
    /// The value of a required option; throws UsageError when absent.
    std::string required(const std::string& name) const;
    /// An integer in [lo, hi]; throws UsageError naming the option otherwise.
    int integer(const std::string& name, int fallback, int lo, int hi) const;

private:
    std::string command_;
    std::map<std::string, std::string> values_;
};

/// Parses a whole decimal integer in [lo, hi]; throws UsageError mentioning `what`.
int parse_int(const std::string& text, const std::string& what, int lo, int hi);

}  // namespace rgbdgmm_tool
