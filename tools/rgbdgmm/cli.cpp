#include "cli.hpp"

#include <charconv>

namespace rgbdgmm_tool {

Args::Args(const std::string& command, int argc, char** argv, int first, const std::vector<OptionSpec>& specs)
    : command_(command)
{
    const std::string hint = " (see 'rgbdgmm " + command + " --help')";
    for (int i = first; i < argc; ++i) {
        std::string arg = argv[i];
        if (arg.size() < 3 || arg.compare(0, 2, "--") != 0)
            throw UsageError(command + ": unexpected argument '" + arg + "'" + hint);
        std::string name = arg.substr(2), value;
        bool inline_value = false;
        if (const auto eq = name.find('='); eq != std::string::npos) {
            value = name.substr(eq + 1);
            name = name.substr(0, eq);
            inline_value = true;
        }
        const OptionSpec* spec = nullptr;
        for (const OptionSpec& s : specs)
            if (s.name == name) spec = &s;
        if (!spec) throw UsageError(command + ": unknown option --" + name + hint);
        if (spec->takes_value && !inline_value) {
            if (i + 1 >= argc) throw UsageError(command + ": option --" + name + " needs a value" + hint);
            value = argv[++i];
        } else if (!spec->takes_value && inline_value) {
            throw UsageError(command + ": option --" + name + " takes no value" + hint);
        }
        if (values_.count(name)) throw UsageError(command + ": option --" + name + " given twice");
        values_[name] = value;
    }
}

std::string Args::str(const std::string& name, const std::string& fallback) const
{
    const auto it = values_.find(name);
    return it == values_.end() ? fallback : it->second;
}

std::string Args::required(const std::string& name) const
{
    const auto it = values_.find(name);
    if (it == values_.end() || it->second.empty())
        throw UsageError(command_ + ": --" + name + " is required (see 'rgbdgmm " + command_ + " --help')");
    return it->second;
}

int Args::integer(const std::string& name, int fallback, int lo, int hi) const
{
    const auto it = values_.find(name);
    if (it == values_.end()) return fallback;
    return parse_int(it->second, "--" + name, lo, hi);
}

int parse_int(const std::string& text, const std::string& what, int lo, int hi)
{
    long long v = 0;
    const char* end = text.data() + text.size();
    const auto res = std::from_chars(text.data(), end, v);
    if (text.empty() || res.ec != std::errc() || res.ptr != end || v < lo || v > hi)
        throw UsageError(what + " '" + text + "': expected a whole number from " + std::to_string(lo) + " to " +
                         std::to_string(hi));
    return static_cast<int>(v);
}

}  // namespace rgbdgmm_tool
