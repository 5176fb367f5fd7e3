#pragma once
// An animated glTF re-read independently of our reader: the GLB chunks by hand, the JSON by
// nlohmann_json, accessors (sparse ones too) and the weight sampler by the glTF 2.0 spec.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mm::test {

struct Glb {
  nlohmann::json doc;
  std::string bin;
};

inline Glb read_glb(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 28) {
    ADD_FAILURE() << path << ": only " << bytes.size() << " bytes";
    return {};
  }
  const auto u32 = [&](std::size_t at) {
    std::uint32_t x;
    std::memcpy(&x, bytes.data() + at, 4);
    return x;
  };
  EXPECT_EQ(bytes.substr(0, 4), "glTF");
  EXPECT_EQ(u32(4), 2u);
  EXPECT_EQ(u32(8), bytes.size());
  const std::uint32_t json_len = u32(12);
  EXPECT_EQ(bytes.substr(16, 4), "JSON");
  EXPECT_EQ(json_len % 4, 0u);
  Glb g;
  g.doc = nlohmann::json::parse(bytes.substr(20, json_len));
  const std::size_t bin_at = 20 + json_len;
  if (bin_at + 8 > bytes.size()) {
    ADD_FAILURE() << path << ": no BIN chunk";
    return g;
  }
  const std::uint32_t bin_len = u32(bin_at);
  EXPECT_EQ(bytes.substr(bin_at + 4, 4), std::string("BIN\0", 4));
  EXPECT_EQ(bin_len % 4, 0u);
  EXPECT_EQ(bin_at + 8 + bin_len, bytes.size());
  EXPECT_FALSE(g.doc["buffers"][0].contains("uri"));
  const std::size_t byte_length = g.doc["buffers"][0]["byteLength"].get<std::size_t>();
  EXPECT_LT(bin_len - byte_length, 4u);  // the chunk's padding only
  g.bin = bytes.substr(bin_at + 8, byte_length);
  return g;
}

inline std::vector<float> floats(const Glb& g, int accessor) {
  const nlohmann::json& a = g.doc["accessors"][accessor];
  EXPECT_EQ(a["componentType"], 5126);
  const int width = a["type"] == "SCALAR" ? 1 : 3;
  std::vector<float> out(width * a["count"].get<std::size_t>(), 0.0f);
  if (a.contains("bufferView")) {
    const nlohmann::json& v = g.doc["bufferViews"][a["bufferView"].get<int>()];
    EXPECT_GE(v["byteLength"].get<std::size_t>(), out.size() * 4);
    std::memcpy(out.data(), g.bin.data() + v["byteOffset"].get<std::size_t>(), out.size() * 4);
  }
  if (a.contains("sparse")) {
    const nlohmann::json& s = a["sparse"];
    const std::size_t n = s["count"];
    const nlohmann::json& iv = g.doc["bufferViews"][s["indices"]["bufferView"].get<int>()];
    const nlohmann::json& vv = g.doc["bufferViews"][s["values"]["bufferView"].get<int>()];
    for (std::size_t e = 0; e < n; ++e) {
      std::uint32_t i;
      std::memcpy(&i, g.bin.data() + iv["byteOffset"].get<std::size_t>() + 4 * e, 4);
      std::memcpy(out.data() + width * i, g.bin.data() + vv["byteOffset"].get<std::size_t>() + 4 * width * e,
                  4 * width);
    }
  }
  return out;
}

// glTF 2.0 §3.11 "Animations" and Appendix C "Interpolation", for a `weights` channel of m targets.
inline std::vector<double> sample(const Glb& g, double t) {
  const nlohmann::json& sampler = g.doc["animations"][0]["samplers"][0];
  const std::vector<float> in = floats(g, sampler["input"]);
  const std::vector<float> out = floats(g, sampler["output"]);
  const std::string kind = sampler["interpolation"];
  const std::size_t K = in.size();
  const bool cubic = kind == "CUBICSPLINE";
  const std::size_t m = out.size() / K / (cubic ? 3 : 1);
  const auto value = [&](std::size_t k, std::size_t j) { return double(out[(cubic ? 3 * k + 1 : k) * m + j]); };
  std::vector<double> w(m);
  if (t <= in.front() || t >= in.back()) {
    const std::size_t k = t <= in.front() ? 0 : K - 1;
    for (std::size_t j = 0; j < m; ++j) w[j] = value(k, j);
    return w;
  }
  std::size_t k = 0;
  while (!(t >= in[k] && t < in[k + 1])) ++k;
  const double td = double(in[k + 1]) - in[k], s = (t - in[k]) / td;
  for (std::size_t j = 0; j < m; ++j) {
    if (kind == "STEP")
      w[j] = value(k, j);
    else if (kind == "LINEAR")
      w[j] = (1 - s) * value(k, j) + s * value(k + 1, j);
    else {
      const double b = out[(3 * k + 2) * m + j], a = out[(3 * (k + 1)) * m + j];
      w[j] = (2 * s * s * s - 3 * s * s + 1) * value(k, j) + td * (s * s * s - 2 * s * s + s) * b +
             (-2 * s * s * s + 3 * s * s) * value(k + 1, j) + td * (s * s * s - s * s) * a;
    }
  }
  return w;
}

}  // namespace mm::test
