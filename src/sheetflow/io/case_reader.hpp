// Reads a case file (TOML) into a validated CaseSpec, and writes a CaseSpec back with every default explicit.
#pragma once

#include <string>

#include "sheetflow/io/case_spec.hpp"
#include "sheetflow/io/toml_table_reader.hpp"

namespace sheetflow {

// Throws CaseError naming the file, line and key for every unknown key, wrong type or value out of range.
// Relative paths inside the case (sizes files, initial state) are resolved against the case file's folder.
CaseSpec read_case_file(const std::string& path);
CaseSpec read_case_text(const std::string& text, const std::string& source_name, const std::string& base_dir = ".");

// The resolved case as TOML: every key, defaults made explicit; reading it back gives the same CaseSpec.
std::string write_case_toml(const CaseSpec& spec);

}  // namespace sheetflow
