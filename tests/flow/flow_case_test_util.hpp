#pragma once
// The InputError helper shared by the flow case-file tests (2-D and 3-D).
#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"
#include "flow_test_util.hpp"
#include "io/flow_case.hpp"

namespace flow_case_files {

// The InputError of loading and setting up the case `text` (written to the
// scratch folder `group`/`name`); a test failure if none is thrown.
inline hfdem::InputError expect_input_error(const std::string& group, const std::string& text, const std::string& name) {
  const std::string path = write_case(scratch(group, name), text);
  try {
    const hfdem::FlowCaseConfig c = hfdem::load_flow_case(path);
    hfdem::setup_flow_problem(c);
  } catch (const hfdem::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError for case " << name;
  return hfdem::InputError("", {}, "none");
}

}  // namespace flow_case_files
