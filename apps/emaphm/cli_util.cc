#include "cli_util.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <system_error>

#include "emaphm/core/error.h"
#include "emaphm/core/yaml.h"

namespace emaphm::cli {

namespace {

std::string CommandPath(const CLI::App* app) {
  std::string path;
  for (const CLI::App* a = app; a != nullptr; a = a->get_parent()) {
    const std::string name = a->get_parent() == nullptr ? "emaphm" : a->get_name();
    path = path.empty() ? name : name + " " + path;
  }
  return path;
}

std::string Suggest(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string near = yaml::ClosestMatch(word, candidates);
  return near.empty() ? std::string() : fmt::format(" (did you mean '{}'?)", near);
}

std::vector<std::string> SubcommandNames(const CLI::App* app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app->get_subcommands({})) names.push_back(sub->get_name());
  return names;
}

std::string Join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

}  // namespace

std::optional<std::string> DescribeUsageError(const CLI::App& app, int argc,
                                              const char* const* argv) {
  const CLI::App* cur = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string tok = argv[i];
    if (tok == "--") break;
    const bool negative_number =
        tok.size() > 1 && tok[0] == '-' &&
        (std::isdigit(static_cast<unsigned char>(tok[1])) || tok[1] == '.');
    if (tok.size() > 1 && tok[0] == '-' && !negative_number) {
      const std::string name = tok.substr(0, tok.find('='));
      const CLI::Option* opt = cur->get_option_no_throw(name);
      if (opt == nullptr && name.rfind("--", 0) != 0 && name.size() > 2) {
        opt = cur->get_option_no_throw(name.substr(0, 2));  // -ofile
      }
      if (opt == nullptr) {
        std::vector<std::string> names;
        for (const CLI::Option* o : cur->get_options()) {
          for (const auto& l : o->get_lnames()) names.push_back("--" + l);
          for (const auto& s : o->get_snames()) names.push_back("-" + s);
        }
        return fmt::format("unknown option '{}' for '{}'{}", name, CommandPath(cur),
                           Suggest(name, names));
      }
      if (tok.find('=') == std::string::npos && opt->get_type_size_min() > 0 &&
          name.size() == tok.size()) {
        ++i;  // its value
      }
      continue;
    }
    const std::vector<std::string> subs = SubcommandNames(cur);
    if (subs.empty()) continue;
    const CLI::App* next = nullptr;
    for (const CLI::App* sub : cur->get_subcommands({})) {
      if (sub->check_name(tok)) next = sub;
    }
    if (next != nullptr) {
      cur = next;
      continue;
    }
    if (cur->get_options([](const CLI::Option* o) { return o->get_positional(); }).empty()) {
      return fmt::format("unknown command '{}' for '{}'{} (commands: {})", tok, CommandPath(cur),
                         Suggest(tok, subs), Join(subs));
    }
  }
  const std::vector<std::string> subs = SubcommandNames(cur);
  if (!subs.empty() && cur->get_require_subcommand_min() > 0) {
    return fmt::format("'{}' needs a command: {} (see '{} --help')", CommandPath(cur), Join(subs),
                       CommandPath(cur));
  }
  return std::nullopt;
}

void RequireFileKind(const std::string& path, FileKind expected, const std::string& what) {
  const FileKind kind = DetectFileKind(path);
  if (kind == expected || kind == FileKind::kMissing || kind == FileKind::kOther) return;
  throw InputError(SourceMark{path, 0, 0}, "",
                   fmt::format("is {}; expected {}", DescribeFileKind(kind), what));
}

std::string FormatBytes(std::uintmax_t bytes) {
  const double b = static_cast<double>(bytes);
  if (b >= 1e9) return fmt::format("{:.1f} GB", b / 1e9);
  if (b >= 1e6) return fmt::format("{:.1f} MB", b / 1e6);
  if (b >= 1e3) return fmt::format("{:.1f} kB", b / 1e3);
  return fmt::format("{} B", bytes);
}

void RefuseToOverwriteInput(const std::string& option, const std::string& output,
                            const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  if (output.empty()) return;
  for (const std::string& in : inputs) {
    std::error_code ec;
    const bool same = fs::equivalent(output, in, ec) ||
                      fs::weakly_canonical(output, ec) == fs::weakly_canonical(in, ec);
    if (same) {
      throw InputError(fmt::format(
          "{} {}: this is the input file {}; refusing to overwrite the input (choose another "
          "output file)",
          option, output, in));
    }
  }
}

bool StderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

std::string TimeSeriesFormat(const std::string& path, const std::string& format,
                             const char* option) {
  if (!format.empty()) {
    if (format == "h5" || format == "hdf5") return "h5";
    if (format == "csv") return "csv";
    throw InputError(fmt::format("--format: unknown format '{}' (expected h5 or csv)", format));
  }
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  if (ext == "h5" || ext == "hdf5") return "h5";
  if (ext == "csv") return "csv";
  throw InputError(fmt::format(
      "{} {}: cannot tell the format from the extension (use .h5 or .csv, or --format)", option,
      path));
}

void RequireWritableDirectory(const std::string& path, const char* option) {
  namespace fs = std::filesystem;
  const fs::path parent = fs::path(path).parent_path();
  const fs::path dir = parent.empty() ? fs::path(".") : parent;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(
        fmt::format("{} {}: directory '{}' does not exist", option, path, dir.string()));
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw InputError(
        fmt::format("{} {}: directory '{}' is not writable", option, path, dir.string()));
  }
}

Progress::Progress(std::string label) : label_(std::move(label)), enabled_(StderrIsTerminal()) {}

Progress::~Progress() { Finish(); }

void Progress::Update(double fraction) {
  if (!enabled_ || finished_) return;
  const int percent = static_cast<int>(fraction * 100.0);
  if (percent == last_percent_) return;
  last_percent_ = percent;
  std::fprintf(stderr, "\r%s %3d%%", label_.c_str(), percent);
  std::fflush(stderr);
}

void Progress::Finish() {
  if (!enabled_ || finished_) return;
  finished_ = true;
  if (last_percent_ >= 0) std::fprintf(stderr, "\r%s done\n", label_.c_str());
}

}  // namespace emaphm::cli
