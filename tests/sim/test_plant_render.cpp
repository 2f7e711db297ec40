// Headless rendering (sim/renderer.hpp): one frame of models/frank.xml at the home keyframe from each MJCF
// camera, written as a PNG. The frame must show something: many distinct colours, and the pixels under the
// table (overview) differ from the sky's. Skipped when this machine has no EGL / OpenGL (GTEST_SKIP).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <set>

#include "compliant/sim/renderer.hpp"

namespace compliant {
namespace {

const std::string kRoot = COMPLIANT_SOURCE_DIR;

struct Model {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  Model() {
    char err[1000] = "";
    m = mj_loadXML((kRoot + "/models/frank.xml").c_str(), nullptr, err, sizeof(err));
    if (m) d = mj_makeData(m);
  }
  ~Model() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

TEST(PlantRender, SnapshotFromEachCameraIsAPictureNotOneColour) {
  Model model;
  ASSERT_NE(model.m, nullptr);
  mj_resetDataKeyframe(model.m, model.d, mj_name2id(model.m, mjOBJ_KEY, "home"));
  mj_forward(model.m, model.d);
  std::unique_ptr<Renderer> r;
  try {
    r = std::make_unique<Renderer>(model.m, 320, 240);
  } catch (const RenderError& e) {
    GTEST_SKIP() << "no headless rendering here: " << e.what();
  }
  ASSERT_EQ(r->width(), 320);
  ASSERT_EQ(r->height(), 240);
  for (const char* camera : {"overview", "insertion"}) {
    const std::string path = "/tmp/compliant_test_render_" + std::string(camera) + ".png";
    std::remove(path.c_str());
    r->snapshot(model.d, path, camera);
    const std::vector<unsigned char>& px = r->pixels();
    ASSERT_EQ(px.size(), 320u * 240u * 3u);
    std::set<unsigned> colours;
    for (std::size_t i = 0; i < px.size(); i += 3) colours.insert(px[i] << 16 | px[i + 1] << 8 | px[i + 2]);
    EXPECT_GT(colours.size(), 100u) << camera;  // shading, several materials; one colour = nothing drawn
    // The top row (sky) and the bottom row (floor / table) differ.
    long diff = 0;
    for (int x = 0; x < 320; ++x)
      for (int c = 0; c < 3; ++c) diff += std::abs(px[3 * x + c] - px[3 * (239 * 320 + x) + c]);
    EXPECT_GT(diff, 320 * 30) << camera;
    // A PNG file: the signature, and more than a header's worth of data.
    std::ifstream f(path, std::ios::binary);
    ASSERT_TRUE(f.good()) << path;
    unsigned char sig[8] = {};
    f.read(reinterpret_cast<char*>(sig), 8);
    const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    EXPECT_TRUE(std::equal(sig, sig + 8, png)) << path;
    f.seekg(0, std::ios::end);
    EXPECT_GT(static_cast<long>(f.tellg()), 5000L) << path;
  }
  EXPECT_THROW(r->render(model.d, "no_such_camera"), RenderError);
  // A second renderer after the first is gone (the EGL display is process-wide and stays initialised).
  r.reset();
  Renderer again(model.m, 64, 48);
  again.render(model.d, "overview");
  EXPECT_EQ(again.pixels().size(), 64u * 48u * 3u);
}

}  // namespace
}  // namespace compliant
