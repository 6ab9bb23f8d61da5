// Fuzz target: the CLI's option parsing. The bytes are split at NUL and newline
// into arguments after `obscura render`; any error message is fine.
#include <string>
#include <vector>

#include "options.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::vector<std::string> args = {"obscura", "render"};
    std::string current;
    for (size_t i = 0; i < size; ++i) {
        if (data[i] == 0 || data[i] == '\n') {
            args.push_back(current);
            current.clear();
        } else {
            current += char(data[i]);
        }
    }
    args.push_back(current);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    obscura::cli::CommonOptions options;
    (void)obscura::cli::parseCommon(int(args.size()), argv.data(), 2, options, nullptr, nullptr);
    return 0;
}
