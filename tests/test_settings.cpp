// Settings files: XML and JSON hold the same content, round-trip, and apply by object count.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "multimorph/anim/settings.h"
#include "multimorph/core/errors.h"
#include "multimorph/io/settings_file.h"
#include "scratch_dir.h"
#include "test_meshes.h"

namespace fs = std::filesystem;

namespace mm {
namespace {

Animation sample() {
  Animation a(3, {.interpolation = Interpolation::cubic,
                  .mode = BlendMode::average,
                  .base = 1,
                  .coordinates = PolygonCoordinates::mean_value,
                  .names = {"cube", "G", "cylinder"}});
  a.add_key(0.0, std::vector<double>{0.25, 0.25, 0.5});
  a.add_key(0.1, std::vector<double>{1.0 / 3.0, 0.1, 2e-17});  // digits that need round-trip printing
  a.add_point_key(2.5, {0.1, -0.2});
  return a;
}

void expect_same(const Animation& a, const Animation& b) {
  EXPECT_EQ(a.object_count(), b.object_count());
  EXPECT_EQ(a.options().interpolation, b.options().interpolation);
  EXPECT_EQ(a.options().mode, b.options().mode);
  EXPECT_EQ(a.options().method, b.options().method);
  EXPECT_EQ(a.options().base, b.options().base);
  EXPECT_EQ(a.options().coordinates, b.options().coordinates);
  EXPECT_EQ(a.options().names, b.options().names);
  ASSERT_EQ(a.keys().size(), b.keys().size());
  for (std::size_t k = 0; k < a.keys().size(); ++k) {
    EXPECT_EQ(a.keys()[k].time, b.keys()[k].time);
    EXPECT_EQ(a.keys()[k].weights, b.keys()[k].weights);  // bit for bit
    EXPECT_EQ(a.keys()[k].point.has_value(), b.keys()[k].point.has_value());
    if (a.keys()[k].point) {
      EXPECT_EQ(*a.keys()[k].point, *b.keys()[k].point);
    }
  }
}

TEST(Settings, XmlAndJsonRoundTrip) {
  const Animation a = sample();
  for (SettingsFormat f : {SettingsFormat::xml, SettingsFormat::json}) {
    const std::string text = format_settings(a, f);
    expect_same(a, parse_settings(text, "mem"));
  }
  // XML -> JSON -> XML: the same content, the same text.
  const Animation from_xml = parse_settings(format_settings(a, SettingsFormat::xml), "a.xml");
  const std::string json = format_settings(from_xml, SettingsFormat::json);
  const Animation from_json = parse_settings(json, "a.json");
  expect_same(a, from_json);
  EXPECT_EQ(format_settings(from_json, SettingsFormat::xml), format_settings(a, SettingsFormat::xml));
}

// The blend method is written only when rigid (linear files stay as they were) and read back.
TEST(Settings, RigidMethodRoundTripsAndLinearIsTheDefault) {
  Animation a = sample();
  EXPECT_EQ(format_settings(a, SettingsFormat::json).find("method"), std::string::npos);
  a.set_method(BlendMethod::rigid);
  for (SettingsFormat f : {SettingsFormat::xml, SettingsFormat::json}) {
    const std::string text = format_settings(a, f);
    EXPECT_NE(text.find("rigid"), std::string::npos) << text;
    EXPECT_EQ(parse_settings(text, "mem").options().method, BlendMethod::rigid);
    EXPECT_EQ(parse_settings(text, "mem").blend_options().method, BlendMethod::rigid);
  }
  EXPECT_THROW((void)parse_settings(R"(<multimorph-animation objects="2" method="curved">
      <key time="0" weights="1,0"/><key time="1" weights="0,1"/></multimorph-animation>)",
                                    "bad.xml"),
               IoError);
}

// In-betweens are part of the settings (XML <inbetween>, JSON "inbetweens"), read back exactly, and
// checked against the object count and base.
TEST(Settings, InbetweensRoundTrip) {
  Animation a(3, {.base = 0});
  a.add_key(0.0, std::vector<double>{0, 0, 0});
  a.add_key(1.0, std::vector<double>{0, 1, 0});
  a.set_inbetweens({{.target = 1, .object = 2, .weight = 0.3}});
  for (SettingsFormat f : {SettingsFormat::xml, SettingsFormat::json}) {
    const Animation back = parse_settings(format_settings(a, f), "mem");
    ASSERT_EQ(back.options().inbetweens.size(), 1u);
    EXPECT_EQ(back.options().inbetweens[0].object, 2);
    EXPECT_EQ(back.options().inbetweens[0].target, 1);
    EXPECT_EQ(back.options().inbetweens[0].weight, 0.3);
    EXPECT_EQ(back.blend_options().inbetweens.size(), 1u);
    // Half way in time is weight 0.5 on the target: past its in-between at 0.3.
    const std::vector<double> c = back.coefficients(0.5);
    EXPECT_NEAR(c[1], (0.5 - 0.3) / 0.7, 1e-12);
    EXPECT_NEAR(c[2], 1 - (0.5 - 0.3) / 0.7, 1e-12);
  }
  EXPECT_THROW(a.set_inbetweens({{.target = 1, .object = 0, .weight = 0.5}}), InvalidInput);  // the base
  EXPECT_THROW((void)parse_settings(R"(<multimorph-animation objects="3"><inbetween object="2" target="1" weight="1"/>
      <key time="0" weights="1,0,0"/><key time="1" weights="0,1,0"/></multimorph-animation>)",
                                    "bad.xml"),
               IoError);
  EXPECT_THROW(
      (void)parse_settings(R"({"multimorph_animation": 1, "objects": 3, "inbetweens": [{"object": 5, "target": 1,
      "weight": 0.5}], "keys": [{"time": 0, "weights": [1, 0, 0]}, {"time": 1, "weights": [0, 1, 0]}]})",
                           "bad.json"),
      IoError);
}

// The path through the in-betweens: written only when smooth (XML inbetween-path, JSON
// "inbetween_path"), read back, an unknown name refused; absent is linear.
TEST(Settings, InbetweenPathRoundTrip) {
  Animation a(3);
  a.add_key(0.0, std::vector<double>{0, 0, 0});
  a.add_key(1.0, std::vector<double>{0, 1, 0});
  a.set_inbetweens({{.target = 1, .object = 2, .weight = 0.3}});
  EXPECT_EQ(format_settings(a, SettingsFormat::xml).find("inbetween-path"), std::string::npos);
  EXPECT_EQ(format_settings(a, SettingsFormat::json).find("inbetween_path"), std::string::npos);
  a.set_inbetween_path(InbetweenPath::smooth);
  for (SettingsFormat f : {SettingsFormat::xml, SettingsFormat::json}) {
    const Animation back = parse_settings(format_settings(a, f), "mem");
    EXPECT_EQ(back.options().inbetween_path, InbetweenPath::smooth);
    EXPECT_EQ(back.blend_options().inbetween_path, InbetweenPath::smooth);
    EXPECT_EQ(back.coefficients(0.5), a.coefficients(0.5));
  }
  EXPECT_THROW((void)parse_settings(R"(<multimorph-animation objects="3" inbetween-path="curvy">
      <key time="0" weights="1,0,0"/><key time="1" weights="0,1,0"/></multimorph-animation>)",
                                    "bad.xml"),
               IoError);
  EXPECT_THROW((void)parse_settings(R"({"multimorph_animation": 1, "objects": 3, "inbetween_path": "curvy",
      "keys": [{"time": 0, "weights": [1, 0, 0]}, {"time": 1, "weights": [0, 1, 0]}]})",
                                    "bad.json"),
               IoError);
}

TEST(Settings, FilesByExtension) {
  const fs::path dir = mm::test::scratch_root("settings");
  fs::create_directories(dir);
  const Animation a = sample();
  write_settings(dir / "a.xml", a);
  write_settings(dir / "a.json", a);
  EXPECT_GT(fs::file_size(dir / "a.xml"), 0u);
  expect_same(a, read_settings(dir / "a.xml"));
  expect_same(a, read_settings(dir / "a.json"));
  EXPECT_THROW(write_settings(dir / "a.txt", a), IoError);
  EXPECT_THROW((void)read_settings(dir / "missing.xml"), IoError);
  fs::remove_all(dir);
}

TEST(Settings, HandWrittenMinimalFiles) {
  const Animation x = parse_settings(R"(<multimorph-animation objects="2">
      <key time="0" weights="1,0"/><key time="1" weights="0, 1"/></multimorph-animation>)",
                                     "x");
  const Animation j = parse_settings(R"({"multimorph_animation": 1, "objects": 2,
      "keys": [{"time": 0, "weights": [1, 0]}, {"time": 1, "weights": [0, 1]}]})",
                                     "j");
  expect_same(x, j);
  EXPECT_EQ(x.options().interpolation, Interpolation::linear);
  EXPECT_EQ(x.options().mode, BlendMode::relative);
  EXPECT_DOUBLE_EQ(x.evaluate(0.5)[1], 0.5);
}

TEST(Settings, ReusedOnASecondSetOfTheSameCount) {
  const Animation a = parse_settings(format_settings(sample(), SettingsFormat::json), "a");
  const TriMesh t = test::grid_torus(8, 6), c = test::cube();
  const CompatibleSet s1 = make_compatible_set({t, t, t}, {"a", "b", "c"});
  const CompatibleSet s2 = make_compatible_set({c, c, c}, {"x", "y", "z"});  // other names, other mesh
  EXPECT_NO_THROW(check_applies_to(a, s1));
  EXPECT_NO_THROW(check_applies_to(a, s2));
}

TEST(Settings, WrongCountIsRefused) {
  const Animation a = sample();
  const TriMesh c = test::cube();
  const CompatibleSet four = make_compatible_set({c, c, c, c}, {"a", "b", "c", "d"});
  try {
    check_applies_to(a, four);
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("settings for 3 objects, the set has 4"), std::string::npos) << e.what();
  }
}

TEST(Settings, BadFilesGiveIoErrorsWithTheSource) {
  const char* bad[] = {
      "",
      "hello",
      "<multimorph-animation objects=\"2\"><key time=\"0\" weights=\"1,0\"/>",  // unterminated
      "<other/>",
      "<multimorph-animation><key time=\"0\" weights=\"1,0\"/></multimorph-animation>",  // no count
      "<multimorph-animation objects=\"2\"><key time=\"0\" weights=\"1,x\"/></multimorph-animation>",
      "<multimorph-animation objects=\"2\"><key time=\"0\" weights=\"1,0,0\"/></multimorph-animation>",
      "<multimorph-animation objects=\"2\"><key time=\"0\" weights=\"1,0\"/><key time=\"0\" "
      "weights=\"0,1\"/></multimorph-animation>",
      "<multimorph-animation objects=\"2\" mode=\"sideways\"><key time=\"0\" weights=\"1,0\"/></multimorph-animation>",
      "<multimorph-animation objects=\"3\"><key time=\"0\" point=\"9,9\"/></multimorph-animation>",
      "{\"multimorph_animation\": 1, \"objects\": 2}",
      "{\"multimorph_animation\": 2, \"objects\": 2, \"keys\": []}",
      "{\"multimorph_animation\": 1, \"objects\": 2, \"keys\": [{\"time\": \"0\", \"weights\": [1, 0]}]}",
      "{\"multimorph_animation\": 1, \"objects\": 2, \"keys\": [{\"time\": 0, \"weights\": [1, \"a\"]}]}",
      "{\"multimorph_animation\": 1, \"objects\": 2, \"keys\": [{\"time\": 0}]}",
      "{\"multimorph_animation\": 1, \"objects\": 2, \"base\": 2, \"keys\": []}",
      "{\"multimorph_animation\": 1,",
  };
  for (const char* text : bad) {
    try {
      (void)parse_settings(text, "bad.file");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const IoError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("bad.file: ", 0), 0u) << e.what();
    }
  }
}

}  // namespace
}  // namespace mm
