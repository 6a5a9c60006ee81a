// Scene model: the built-in scenes, the strict scene JSON reader, mesh framing, the camera.
#include "scene/scene_loader.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "core/error.h"

namespace shadelab {
namespace {

std::string ErrorOf(const std::string& json_text) {
    try {
        ParseSceneJson(json_text, "s.json", ".");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(BenchSphere, MatchesTheDesignContract) {
    Scene s = BenchSphere(64);
    ASSERT_EQ(s.objects.size(), 1u);
    const Object& o = s.objects[0];
    // 64 slices, 32 stacks: 64 * 30 quads + 2 * 64 pole triangles.
    EXPECT_EQ(o.mesh.FaceCount(), size_t(64 * 30 + 128));
    EXPECT_EQ(o.mesh.TriangleCount(), size_t(64 * 30 * 2 + 128));
    ASSERT_TRUE(o.exact_sphere.has_value());
    EXPECT_EQ(o.exact_sphere->radius, 1.0f);
    EXPECT_EQ(s.camera.eye, Vec3(0, 0, 3));
    EXPECT_EQ(s.camera.target, Vec3(0));
    EXPECT_EQ(s.camera.up, Vec3(0, 1, 0));
    EXPECT_EQ(s.camera.fovy_degrees, 45.0f);
    EXPECT_EQ(s.camera.near_plane, 0.1f);
    EXPECT_EQ(s.camera.far_plane, 100.0f);
    EXPECT_EQ(s.width, 1024);
    EXPECT_EQ(s.height, 1024);
    ASSERT_EQ(s.lights.size(), 1u);
    EXPECT_EQ(s.lights[0].position, Vec3(2, 2, 3));
    EXPECT_EQ(s.lights[0].intensity, Color(1));
    EXPECT_FALSE(s.lights[0].attenuation.enabled);
    EXPECT_EQ(s.ambient, Color(1));
    EXPECT_EQ(s.background, Color(0));
    EXPECT_EQ(o.material.k_a, 0.1f);
    EXPECT_EQ(o.material.k_d, 0.7f);
    EXPECT_EQ(o.material.k_s, 0.5f);
    EXPECT_EQ(o.material.n, 32.0f);
    EXPECT_EQ(s.specular, SpecularModel::Phong);
    // Analytic normals: every vertex normal is its position on the unit sphere.
    for (size_t i = 0; i < o.mesh.VertexCount(); ++i)
        EXPECT_NEAR(glm::length(o.mesh.normals[i] - o.mesh.positions[i]), 0.0f, 1e-5f) << i;
}

TEST(BenchSphere, SlicesOption) {
    SceneOptions o;
    o.slices = 16;
    Scene s = LoadScene("bench-sphere", o);
    EXPECT_EQ(s.objects[0].mesh.FaceCount(), size_t(16 * 6 + 32));
    o.slices = 2;
    EXPECT_THROW(LoadScene("bench-sphere", o), InputError);
}

TEST(BuiltinScenes, AllLoadAndValidate) {
    for (const BuiltinScene& b : BuiltinScenes()) {
        Scene s = LoadScene(b.name);
        EXPECT_NO_THROW(ValidateScene(s)) << b.name;
        EXPECT_GT(s.TriangleCount(), 0u) << b.name;
    }
    EXPECT_THROW(LoadScene("no-such-scene"), InputError);
}

TEST(Camera, ProjectsTheTargetToTheImageCentre) {
    Camera c;  // eye (0,0,3) looking at the origin
    Vec4 clip = c.ProjectionMatrix(1.0f) * c.ViewMatrix() * Vec4(0, 0, 0, 1);
    EXPECT_NEAR(clip.x / clip.w, 0.0f, 1e-6f);
    EXPECT_NEAR(clip.y / clip.w, 0.0f, 1e-6f);
    // A point at the top of the 45 degree view: y = 3 tan(22.5 deg) at z = 0 maps to ndc y = 1.
    Vec4 top = c.ProjectionMatrix(1.0f) * c.ViewMatrix() * Vec4(0, 3.0f * std::tan(glm::radians(22.5f)), 0, 1);
    EXPECT_NEAR(top.y / top.w, 1.0f, 1e-5f);
    EXPECT_NEAR(glm::length(c.ToEye(Vec3(0, 0, 1)) - Vec3(0, 0, 1)), 0.0f, 1e-6f);
}

TEST(SceneJson, MinimalSceneWithGenerator) {
    Scene s = ParseSceneJson(R"({
        "image": {"width": 320, "height": 200},
        "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "fov": 30},
        "lights": [{"type": "point", "position": [1, 2, 3], "intensity": [1, 0.5, 0.25],
                    "attenuation": [1, 0.1, 0.01]}],
        "objects": [{"name": "ball", "generator": {"type": "uv-sphere", "slices": 8},
                     "material": {"kd": 0.5, "ks": 0, "color": [1, 0, 0]}}]
    })", "s.json", ".");
    EXPECT_EQ(s.width, 320);
    EXPECT_EQ(s.height, 200);
    EXPECT_EQ(s.camera.fovy_degrees, 30.0f);
    ASSERT_EQ(s.lights.size(), 1u);
    EXPECT_EQ(s.lights[0].intensity, Color(1, 0.5f, 0.25f));
    EXPECT_TRUE(s.lights[0].attenuation.enabled);
    EXPECT_FLOAT_EQ(s.lights[0].attenuation.a2, 0.01f);
    ASSERT_EQ(s.objects.size(), 1u);
    EXPECT_EQ(s.objects[0].mesh.FaceCount(), size_t(8 * 2 + 16));
    EXPECT_EQ(s.objects[0].material.k_d, 0.5f);
    EXPECT_EQ(s.objects[0].material.color, Color(1, 0, 0));
}

TEST(SceneJson, ErrorsNameTheFileAndTheField) {
    EXPECT_NE(ErrorOf("{").find("s.json:1: invalid JSON"), std::string::npos) << ErrorOf("{");
    EXPECT_NE(ErrorOf("{\n\"objects\": [,]}").find("s.json:2:"), std::string::npos);
    std::string obj = R"("objects": [{"generator": {"type": "cube"}}])";
    EXPECT_EQ(ErrorOf("{" + obj + ", \"colour\": 1}"), "s.json: colour: unknown key");
    EXPECT_EQ(ErrorOf("{\"objects\": [{\"generator\": {\"type\": \"cube\"}, \"material\": {\"kd\": \"x\"}}]}"),
              "s.json: objects[0].material.kd: expected a number");
    EXPECT_EQ(ErrorOf("{\"objects\": [{\"generator\": {\"type\": \"cube\"}, \"material\": {\"kd\": 1.5}}]}"),
              "s.json: objects[0].material.kd: 1.5 is out of range [0, 1]");
    EXPECT_EQ(ErrorOf("{\"image\": {\"width\": -4, \"height\": 10}, " + obj + "}"),
              "s.json: image: width and height must be positive");
    EXPECT_NE(ErrorOf("{\"image\": {\"width\": 100000, \"height\": 100000}, " + obj + "}").find("too large"),
              std::string::npos);
    EXPECT_EQ(ErrorOf("{}"), "s.json: objects: required (a list of objects)");
    EXPECT_EQ(ErrorOf("{\"objects\": [{\"mesh\": \"missing.obj\"}]}"),
              "s.json: objects[0].mesh: mesh file ./missing.obj does not exist");
    EXPECT_NE(ErrorOf("{\"camera\": {\"eye\": [0, 5, 0], \"up\": [0, 1, 0]}, " + obj + "}").find("looks along its up"),
              std::string::npos);
    EXPECT_EQ(ErrorOf("{\"max_depth\": 1000, " + obj + "}"), "s.json: max_depth: 1000 is out of range [0, 16]");
    EXPECT_EQ(ErrorOf("{\"lights\": [{\"type\": \"area\", \"position\": [0, 1, 0], \"edge_u\": [1, 0, 0], "
                      "\"edge_v\": [0, 0, 1], \"samples\": 5000}], " + obj + "}"),
              "s.json: lights[0].samples: 5000 is out of range [1, 64]");
}

TEST(FrameMesh, CentresAndFitsTheCamera) {
    Mesh m;
    m.positions = {{10, 10, 10}, {12, 10, 10}, {10, 12, 10}};
    m.AddFace({0, 1, 2});
    ComputeFaceNormals(m);
    ComputeVertexNormals(m);
    Scene s = FrameMesh(m, "tri.obj");
    Bounds b = ComputeBounds(s.objects[0].mesh);
    EXPECT_NEAR(glm::length(b.Center()), 0.0f, 1e-5f);
    // The bounding sphere (radius r) lies inside the view: eye distance >= r / sin(22.5 deg).
    float r = glm::length(s.objects[0].mesh.positions[1]);
    EXPECT_GE(glm::length(s.camera.eye - s.camera.target), r / std::sin(glm::radians(22.5f)));
    EXPECT_EQ(s.lights.size(), 1u);
}

}  // namespace
}  // namespace shadelab
