# engine/formats: libPRADA's text formats (symbols, experiences, rules) and `check`.
rulelab_layer_library(rulelab_formats
  SOURCES prada_text.cpp prada_symbols.cpp prada_experiences.cpp prada_rules.cpp prada_check.cpp
  USES rulelab_logic)
