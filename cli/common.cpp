#include "cli/common.h"

#include <fstream>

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

}  // namespace rulelab::cli
