// SPDX-License-Identifier: MIT
#pragma once
// The campaign's run store read directly, as another program would, for the tests.
#include <sqlite3.h>

#include <filesystem>
#include <map>
#include <string>
#include <utility>

// Run key -> (status, attempts); empty when the store cannot be opened.
inline std::map<std::string, std::pair<std::string, int>> stored_runs(const std::filesystem::path& store) {
  std::map<std::string, std::pair<std::string, int>> runs;
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(store.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    return runs;
  }
  sqlite3_busy_timeout(db, 5000);
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, "SELECT run_key, status, attempts FROM runs", -1, &s, nullptr) == SQLITE_OK)
    while (sqlite3_step(s) == SQLITE_ROW)
      runs[reinterpret_cast<const char*>(sqlite3_column_text(s, 0))] = {reinterpret_cast<const char*>(sqlite3_column_text(s, 1)),
                                                                        sqlite3_column_int(s, 2)};
  sqlite3_finalize(s);
  sqlite3_close(db);
  return runs;
}
