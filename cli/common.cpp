#include "cli/common.h"

#include <fstream>

#include "engine/formats/prada_text.h"

namespace rulelab::cli {

Vocabulary LoadSymbols(const std::string& path) { return OrExit(prada::ReadSymbols(path)); }

prada::ExperienceFile LoadExperiences(const Vocabulary& v, const std::string& path) {
  return OrExit(prada::ReadExperiences(v, path));
}

RuleSet LoadRules(const Vocabulary& v, const std::string& path) { return OrExit(prada::ReadRules(v, path)); }

void WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw Exit{kExitFailure, "cannot write '" + path + "'"};
}

State LoadState(const Vocabulary& v, const std::string& path) {
  const std::string text = OrExit(prada::ReadFile(path));
  const auto lines = prada::SplitLines(text);
  for (size_t i = 0; i < lines.size(); ++i) {
    const size_t first = lines[i].find_first_not_of(" \t");
    if (first == std::string_view::npos || lines[i][first] == '#') continue;
    return OrExit(prada::ParseStateLine(v, lines[i], prada::Where(path, i))).state;
  }
  throw Exit{kExitBadInput, path + ": no state line"};
}

}  // namespace rulelab::cli
