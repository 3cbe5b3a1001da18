// CSV table writer: round-trip numbers, empty fields for missing values,
// quoting, atomic writes.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "test_support.hpp"
#include "twcore/csv_table.hpp"
#include "twcore/error.hpp"

using twcore::CsvTable;

TEST_CASE("numbers round-trip exactly and missing values are empty", "[csv]") {
  CsvTable t({"name", "value", "count", "missing"});
  const double x = 36.30000000000001;
  const double tiny = 1.0e-300;
  t.add_row({"a", x, 3, std::optional<double>()});
  t.add_row({"b", tiny, 0, std::nullopt});
  const std::string text = t.to_string();
  std::istringstream in(text);
  std::string header, row1, row2;
  std::getline(in, header);
  std::getline(in, row1);
  std::getline(in, row2);
  CHECK(header == "name,value,count,missing");
  CHECK(row1.substr(row1.size() - 1) == ",");  // empty last field
  // The printed number parses back to the same double (shortest round-trip form).
  const std::string v1 = row1.substr(2, row1.find(',', 2) - 2);
  CHECK(std::strtod(v1.c_str(), nullptr) == x);
  const std::string v2 = row2.substr(2, row2.find(',', 2) - 2);
  CHECK(std::strtod(v2.c_str(), nullptr) == tiny);
  CHECK(text.find("nan") == std::string::npos);
}

TEST_CASE("non-finite numbers are refused, not written as nan", "[csv][input]") {
  CsvTable t({"v"});
  CHECK_THROWS_AS(t.add_row({std::numeric_limits<double>::infinity()}), twcore::NumericalError);
  CHECK_THROWS_WITH(twcore::format_number(std::numeric_limits<double>::quiet_NaN(), "omega_p"),
                    Catch::Contains("omega_p") && Catch::Contains("non-finite"));
}

TEST_CASE("text with commas and quotes is quoted", "[csv]") {
  CsvTable t({"reason"});
  t.add_row({"a, b \"c\""});
  CHECK(t.to_string() == "reason\n\"a, b \"\"c\"\"\"\n");
}

TEST_CASE("a row with the wrong number of values is an error", "[csv][input]") {
  CsvTable t({"a", "b"});
  CHECK_THROWS_WITH(t.add_row({1.0}), Catch::Contains("1 values") && Catch::Contains("2 columns"));
}

TEST_CASE("write is atomic and leaves no temporary file", "[csv]") {
  twmock_test::ScratchDir dir("csv");
  CsvTable t({"x"});
  t.add_row({1.5});
  t.write(dir / "t.csv");
  std::ifstream in(dir / "t.csv");
  std::stringstream ss;
  ss << in.rdbuf();
  CHECK(ss.str() == "x\n1.5\n");
  int n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++n;
  CHECK(n == 1);
  CHECK_THROWS_AS(t.write(dir / "no_such_dir" / "t.csv"), twcore::InputError);
}

TEST_CASE("rows() gives the cells unquoted, as the written file reads back", "[csv]") {
  CsvTable t({"reason", "x"});
  t.add_row({"a, b \"c\"", 0.1});
  REQUIRE(t.rows().size() == 1);
  CHECK(t.rows()[0] == std::vector<std::string>{"a, b \"c\"", "0.1"});
  CHECK(t.to_string() == "reason,x\n\"a, b \"\"c\"\"\",0.1\n");
}

TEST_CASE("the config digits: 12 significant, -0 as 0; shortest round-trips", "[csv]") {
  // 0.1 + 0.2 = 0.30000000000000004 exactly: its shortest text keeps the
  // last digit, the config text (a sweep label) rounds it away.
  CHECK(twcore::format_number(0.1 + 0.2) == "0.30000000000000004");
  CHECK(twcore::format_number(0.1 + 0.2, twcore::Digits::config) == "0.3");
  CHECK(twcore::format_number(-0.0, twcore::Digits::config) == "0");
  CHECK(twcore::format_number(-0.0) == "-0");
  CHECK(twcore::format_number(1.0e-7, twcore::Digits::config) == "1e-07");
  CHECK_THROWS_AS(twcore::format_number(std::numeric_limits<double>::infinity(), twcore::Digits::config),
                  twcore::NumericalError);
}

TEST_CASE("CsvWriter streams the bytes CsvTable writes; nothing is left until commit", "[csv]") {
  twmock_test::ScratchDir dir("csv_writer");
  auto read = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  auto entries = [&] {
    int n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++n;
    return n;
  };
  CsvTable table({"reason", "x"});
  {
    twcore::CsvWriter w(dir / "w.csv", {"reason", "x"});
    // More than the writer's 1 MB buffer, quoting included.
    for (int k = 0; k < 30000; ++k) {
      const std::vector<std::string> row = {"a, b \"c\" " + std::to_string(k) + std::string(40, 'z'), "0.1"};
      table.add_row({row[0], row[1]});
      w.add_row(row);
    }
    CHECK_THROWS_WITH(w.add_row({"one"}), Catch::Contains("1 values") && Catch::Contains("2 columns"));
    CHECK_FALSE(std::filesystem::exists(dir / "w.csv"));
    w.commit();
  }
  CHECK(read(dir / "w.csv") == table.to_string());
  CHECK(entries() == 1);
  {
    twcore::CsvWriter abandoned(dir / "abandoned.csv", {"x"});
    abandoned.add_row({"1"});
  }  // not committed: no file, no temporary
  CHECK(entries() == 1);
  CHECK_THROWS_AS(twcore::CsvWriter(dir / "no_such_dir" / "t.csv", {"x"}), twcore::InputError);
}

TEST_CASE("ECSV: the APE 6 header, YAML-quoted, then the CSV bytes", "[csv]") {
  // ECSV 1.0 (astropy APE 6): "# %ECSV 1.0", "# ---", the YAML header in
  // "# " lines, then the delimited lines; text needing it is a YAML
  // double-quoted scalar (quote and backslash escaped, control characters \xNN).
  const std::string header =
      twcore::ecsv_header({{"omega_p", "float64", "km / (kpc s)", "a \"quoted\" C:\\path, |X| <= L"},
                           {"n", "int64", "", "tab\there"},
                           {"s", "string", "", ""}});
  CHECK(header ==
        "# %ECSV 1.0\n# ---\n# delimiter: ','\n# datatype:\n"
        "# - {name: \"omega_p\", unit: \"km / (kpc s)\", datatype: float64, description: \"a \\\"quoted\\\" "
        "C:\\\\path, |X| <= L\"}\n"
        "# - {name: \"n\", datatype: int64, description: \"tab\\x09here\"}\n"
        "# - {name: \"s\", datatype: string}\n");
  CHECK_THROWS_AS(twcore::ecsv_header({}), twcore::Error);
  CHECK_THROWS_AS(twcore::ecsv_header({{"x", "", "", ""}}), twcore::Error);
  CsvTable t({"omega_p", "n", "s"});
  t.add_row({1.5, 2, "a,b"});
  t.add_row({std::nullopt, 3, ""});
  CHECK(t.to_string(header) == header + t.to_string());
  twmock_test::ScratchDir dir("ecsv_writer");
  {
    twcore::CsvWriter w(dir / "t.ecsv", t.columns(), header);
    for (const auto& row : t.rows()) w.add_row(row);
    w.commit();
  }
  std::ifstream in(dir / "t.ecsv");
  std::stringstream ss;
  ss << in.rdbuf();
  CHECK(ss.str() == header + t.to_string());
  CHECK(twcore::table_file_name("results", twcore::TableFormat::ecsv) == "results.ecsv");
  CHECK(twcore::table_file_name("results", twcore::TableFormat::csv) == "results.csv");
}
