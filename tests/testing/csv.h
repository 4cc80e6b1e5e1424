// Reading a CSV file's rows by column name, for tests of the files the project writes.
#ifndef THOR_TESTS_TESTING_CSV_H_
#define THOR_TESTS_TESTING_CSV_H_

#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace thor::testing {

// Rows of `csv` as column name -> cell; the first line names the columns. A row whose number of
// cells differs from the header's fails the test.
inline std::vector<std::map<std::string, std::string>> ParseCsv(const std::string& csv) {
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::istringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
    return cells;
  };
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    EXPECT_EQ(cells.size(), header.size()) << line;
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < cells.size() && i < header.size(); ++i) row[header[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

}  // namespace thor::testing

#endif  // THOR_TESTS_TESTING_CSV_H_
