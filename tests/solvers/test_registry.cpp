#define BOOST_TEST_MODULE registry
#include <boost/test/unit_test.hpp>

#include <cerrno>
#include <filesystem>
#include <string>
#include <system_error>

#include "solvers/common/errors.h"
#include "solvers/common/names.h"
#include "solvers/common/registry.h"

namespace {

struct Plugin {
  std::string name;
  std::string summary;
  int value = 0;
};

}  // namespace

BOOST_AUTO_TEST_CASE(lookup_by_name_never_falls_through) {
  concord::Registry<Plugin> r("widget");
  r.Add({"alpha", "the first", 1});
  r.Add({"beta", "the second", 2});
  BOOST_TEST(r.Get("beta").value == 2);
  BOOST_TEST(r.Find("gamma") == nullptr);
  BOOST_TEST((r.Names() == std::vector<std::string>{"alpha", "beta"}));
  try {
    r.Get("bta", "scenario.yaml:3:5", "widget.name");
    BOOST_FAIL("an unknown name was accepted");
  } catch (const concord::InputError& e) {
    const std::string m = e.what();
    BOOST_TEST(m.find("scenario.yaml:3:5") != std::string::npos);
    BOOST_TEST(m.find("widget.name") != std::string::npos);
    BOOST_TEST(m.find("unknown widget 'bta'") != std::string::npos);
    BOOST_TEST(m.find("alpha, beta") != std::string::npos);
    BOOST_TEST(m.find("did you mean 'beta'") != std::string::npos);
    BOOST_TEST(concord::ExitCode(e) == 2);
  }
}

BOOST_AUTO_TEST_CASE(a_name_is_registered_once) {
  concord::Registry<Plugin> r("widget");
  r.Add({"alpha", "", 1});
  BOOST_CHECK_THROW(r.Add({"alpha", "", 2}), concord::InternalError);
  BOOST_CHECK_THROW(r.Add({"", "", 2}), concord::InternalError);
  BOOST_TEST(r.Get("alpha").value == 1);
}

BOOST_AUTO_TEST_CASE(error_kinds_map_to_exit_codes) {
  // docs/errors.md: cli-internal-error
  const concord::DimensionError d("gains.yaml:4:3", "robots.2.P", "P", 3, 4, 4, 4);
  BOOST_TEST(std::string(d.what()) == "gains.yaml:4:3: robots.2.P: P is 3 x 4, expected 4 x 4");
  BOOST_TEST(concord::ExitCode(d) == 2);
  try {
    CONCORD_THROW_UNLESS(1 + 1 == 3, "arithmetic");
    BOOST_FAIL("no throw");
  } catch (const concord::InternalError& e) {
    BOOST_TEST(std::string(e.what()).find("1 + 1 == 3 failed at") != std::string::npos);
    BOOST_TEST(concord::ExitCode(e) == 3);
  }
  BOOST_TEST(concord::ExitCode(std::runtime_error("x")) == 3);
  // An I/O failure is exit 1, typed or from std::filesystem; the message names the path and the OS.
  const concord::IoError io = concord::IoError::FromErrno("cannot write", "/out/.x.tmp-1/a.csv", EFBIG);
  BOOST_TEST(std::string(io.what()) == "cannot write /out/.x.tmp-1/a.csv: File too large");
  BOOST_TEST(io.path() == "/out/.x.tmp-1/a.csv");
  BOOST_TEST(io.reason() == "File too large");
  BOOST_TEST(concord::ExitCode(io) == 1);
  const std::filesystem::filesystem_error fe("cannot create directories", "/out/x",
                                             std::make_error_code(std::errc::no_space_on_device));
  BOOST_TEST(concord::ExitCode(fe) == 1);
  BOOST_TEST(concord::ExitCode(std::system_error(std::make_error_code(std::errc::io_error))) == 3);
}
