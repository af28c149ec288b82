#pragma once
// Command-line options of the bench programs: `--key value` pairs, checked against the
// keys a program knows, and the CSV file they write.

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace sbcorla::bench {

class Options {
 public:
  /// Exits with status 2 on an unknown key or a key without a value.
  Options(int argc, char** argv, const std::set<std::string>& known) {
    for (int i = 1; i < argc; i += 2) {
      const std::string key = argv[i];
      if (!known.count(key) || i + 1 >= argc) {
        std::cerr << "unknown option or missing value: " << key << "\n";
        std::exit(2);
      }
      values_[key] = argv[i + 1];
    }
  }
  [[nodiscard]] std::string text(const std::string& key, const std::string& fallback) const {
    const auto it = values_.find(key);
    return it == values_.end() ? fallback : it->second;
  }
  [[nodiscard]] double number(const std::string& key, double fallback) const {
    const auto it = values_.find(key);
    return it == values_.end() ? fallback : std::stod(it->second);
  }
  /// A comma-separated list of integers ("5,10,25").
  [[nodiscard]] std::vector<int> list(const std::string& key, std::vector<int> fallback) const {
    const auto it = values_.find(key);
    if (it == values_.end()) return fallback;
    std::vector<int> out;
    std::stringstream ss(it->second);
    for (std::string x; std::getline(ss, x, ',');) out.push_back(std::stoi(x));
    return out;
  }

 private:
  std::map<std::string, std::string> values_;
};

/// The CSV file, with its header written; exits with status 4 when it cannot be written.
inline std::ofstream openCsv(const std::string& path, const std::string& header) {
  std::ofstream csv(path);
  if (!csv) {
    std::cerr << "cannot write " << path << "\n";
    std::exit(4);
  }
  csv << header << "\n";
  return csv;
}

}  // namespace sbcorla::bench
