// alley-plot: the space-time diagram (SVG) of a slot-by-slot trace (docs/trace-format.md),
// from alley-model --trace or an alley-sim run's trace.csv, drawn by the same code that
// writes every alley-sim run's space-time.svg, so model and firmware diagrams compare 1:1.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "cli/cli_common.hpp"
#include "cli/version_flag.hpp"
#include "report/space_time.hpp"

int main(int argc, char** argv) {
    CLI::App cli{"alley-plot: the space-time diagram (SVG) of a trace from alley-model --trace or alley-sim's trace.csv",
                 "alley-plot"};
    cli.footer(cli::exit_status_footer());
    cli::add_version_flag(cli);
    std::string trace_path, out_path, title;
    cli.add_option("trace", trace_path, "trace CSV (docs/trace-format.md)")->required();
    cli.add_option("-o,--out", out_path, "SVG file to write (default: the trace's name with .svg)");
    cli.add_option("--title", title, "title (default: from the trace's parameters)");
    if (const int rc = cli::parse(cli, argc, argv); rc >= 0) return rc;
    std::ifstream in(trace_path, std::ios::binary);
    if (!in) {   // the input named on the command line: bad input
        std::fprintf(stderr, "alley-plot: cannot read %s\n", trace_path.c_str());
        return cli::kExitUsage;
    }
    // At most 256 MiB (a 10v10 run of 600 slots is about 300 KB): a device that never ends,
    // such as /dev/zero, is refused instead of read forever.
    constexpr size_t kMaxTraceBytes = size_t{256} << 20;
    std::string text;
    char chunk[1 << 16];
    while (text.size() <= kMaxTraceBytes && in.read(chunk, sizeof chunk).gcount() > 0)
        text.append(chunk, size_t(in.gcount()));
    if (text.size() > kMaxTraceBytes) {
        std::fprintf(stderr, "alley-plot: %s is larger than 256 MiB: not a trace\n", trace_path.c_str());
        return cli::kExitUsage;
    }
    if (out_path.empty()) {
        out_path = trace_path;
        if (auto dot = out_path.rfind('.'); dot != std::string::npos && out_path.find('/', dot) == std::string::npos)
            out_path.erase(dot);
        out_path += ".svg";
    }
    try {
        const sim::Trace t = sim::parse_trace(text, trace_path);
        std::ofstream out(out_path, std::ios::binary);
        out << sim::space_time_svg(t, title);
        if (!out.flush()) {
            std::fprintf(stderr, "alley-plot: cannot write %s\n", out_path.c_str());
            return cli::kExitFailure;
        }
        std::printf("alley-plot: %s (%zu rows) -> %s\n", trace_path.c_str(), t.rows.size(), out_path.c_str());
    } catch (const sim::TraceError& e) {   // a malformed trace: the file and line, bad input
        std::fprintf(stderr, "alley-plot: %s\n", e.what());
        return cli::kExitUsage;
    }
    return 0;
}
