# engine/formats: libPRADA's text formats (symbols, experiences, rules) and `check`; PPDDL 1.0
# (parser, checks, writer, import to NID rules and export of them; docs/ppddl.md).
rulelab_layer_library(rulelab_formats
  SOURCES prada_text.cpp prada_symbols.cpp prada_experiences.cpp prada_rules.cpp prada_check.cpp
          ppddl_lexer.cpp ppddl_parser.cpp ppddl_check.cpp ppddl_writer.cpp ppddl_formulas.cpp ppddl_effects.cpp
          ppddl_import.cpp ppddl_export.cpp
  USES rulelab_logic)
