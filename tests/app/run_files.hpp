// Comparing the results of two run folders: CSV files byte for byte, snapshot datasets value for value.
#pragma once

#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "sheetflow_binary.hpp"

namespace sheetflow::testing {

namespace fs = std::filesystem;

// Every numeric dataset of an HDF5 file, read as doubles, by path.
inline void collect(hid_t group, const std::string& prefix, std::vector<std::pair<std::string, std::vector<double>>>& out) {
  hsize_t n = 0;
  H5Gget_num_objs(group, &n);
  for (hsize_t i = 0; i < n; ++i) {
    char name[256];
    H5Gget_objname_by_idx(group, i, name, sizeof name);
    const std::string path = prefix + name;
    if (H5Gget_objtype_by_idx(group, i) == H5G_GROUP) {
      const hid_t g = H5Gopen2(group, name, H5P_DEFAULT);
      collect(g, path + "/", out);
      H5Gclose(g);
      continue;
    }
    const hid_t d = H5Dopen2(group, name, H5P_DEFAULT);
    const hid_t space = H5Dget_space(d);
    std::vector<double> values(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
    if (!values.empty()) H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    out.emplace_back(path, std::move(values));
    H5Sclose(space);
    H5Dclose(d);
  }
}

inline std::vector<std::pair<std::string, std::vector<double>>> datasets_of(const fs::path& file) {
  std::vector<std::pair<std::string, std::vector<double>>> all;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) {
    ADD_FAILURE() << "cannot open " << file;
    return all;
  }
  collect(f, "", all);
  H5Fclose(f);
  return all;
}

// The run folders hold the same results: every CSV byte for byte, every snapshot dataset value for value.
inline void expect_same_results(const fs::path& a, const fs::path& b, const std::vector<std::string>& csvs) {
  for (const auto& f : csvs) EXPECT_EQ(read_text(b / f), read_text(a / f)) << f;
  ASSERT_TRUE(fs::exists(b / "snapshots.h5"));
  const auto x = datasets_of(a / "snapshots.h5"), y = datasets_of(b / "snapshots.h5");
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    EXPECT_EQ(x[k].first, y[k].first);
    EXPECT_EQ(x[k].second, y[k].second) << x[k].first;
  }
  EXPECT_FALSE(fs::exists(b / "checkpoint.bin")) << "a complete run leaves no checkpoint";
}

}  // namespace sheetflow::testing
