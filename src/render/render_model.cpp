// The passes of `capriccio render`: an optional shadow map from the sun, a geometry pass that
// writes planar depth, ids and normals at pixel centres, and a multisampled colour pass.
#include "capriccio/render/render_model.h"

#include "capriccio/core/error.h"
#include "gl_context.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>

namespace capriccio::render {
namespace {

constexpr Rgb kSun{1.30f, 1.20f, 1.05f};     // as the analytic sample scenes
constexpr Rgb kAmbient{0.28f, 0.32f, 0.40f}; // sky irradiance of an upward surface
constexpr Rgb kZenith{0.22f, 0.38f, 0.75f};
constexpr Rgb kHorizon{0.68f, 0.76f, 0.86f};

/// Column-major float copy of a double matrix, for glUniformMatrix4fv.
std::array<float, 16> to_float(const glm::dmat4& m) {
    std::array<float, 16> out{};
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            out[std::size_t(c * 4 + r)] = float(m[c][r]);
    return out;
}

void set_matrix(GLint location, const glm::dmat4& m) {
    const auto f = to_float(m);
    glUniformMatrix4fv(location, 1, GL_FALSE, f.data());
}

void set_vec3(GLint location, glm::dvec3 v) {
    glUniform3f(location, float(v.x), float(v.y), float(v.z));
}

void set_rgb(GLint location, Rgb c) {
    glUniform3f(location, c.r, c.g, c.b);
}

/// Camera space to OpenGL clip space, from the intrinsics in pixels (docs/epix-format.md):
/// window x = u, window y = height − v, clip z from `near`..`far`.
glm::dmat4 camera_to_clip(const Camera& camera, double near, double far) {
    const Intrinsics& k = camera.intrinsics();
    const double w = camera.width(), h = camera.height();
    glm::dmat4 p(0.0);
    p[0][0] = 2.0 * k.fx / w;
    p[1][1] = 2.0 * k.fy / h;
    if (camera.kind() == ProjectionKind::Perspective) {
        p[2][0] = (2.0 * k.cx - w) / w;
        p[2][1] = (h - 2.0 * k.cy) / h;
        p[2][2] = (far + near) / (far - near);
        p[3][2] = -2.0 * far * near / (far - near);
        p[2][3] = 1.0;
    } else {
        p[3][0] = (2.0 * k.cx - w) / w;
        p[3][1] = (h - 2.0 * k.cy) / h;
        p[2][2] = 2.0 / (far - near);
        p[3][2] = -(far + near) / (far - near);
        p[3][3] = 1.0;
    }
    return p;
}

/// Near and far planes that hold the whole model: the camera-space z of the bounding box.
std::pair<double, double> clip_range(const Model& model, const Camera& camera) {
    double z_min = std::numeric_limits<double>::infinity(), z_max = -z_min;
    for (int i = 0; i < 8; ++i) {
        const glm::dvec3 c{(i & 1) ? model.bounds_max.x : model.bounds_min.x,
                           (i & 2) ? model.bounds_max.y : model.bounds_min.y,
                           (i & 4) ? model.bounds_max.z : model.bounds_min.z};
        const double z = (camera.world_to_camera() * glm::dvec4(c, 1.0)).z;
        z_min = std::min(z_min, z);
        z_max = std::max(z_max, z);
    }
    const double far = std::max(z_max, 1e-6) * 1.01 + 1e-6;
    const double floor = far * 1e-6; // planar depth is always > 0
    const double near = std::max(z_min * 0.99, floor);
    return {near, far};
}

/// The sun's orthographic view of the model's bounding sphere, depth in [−1, 1] from the sun.
glm::dmat4 world_to_light(const Model& model, glm::dvec3 sun, double& radius) {
    const glm::dvec3 centre = 0.5 * (model.bounds_min + model.bounds_max);
    radius = std::max(0.5 * glm::length(model.bounds_max - model.bounds_min), 1e-6) * 1.01;
    const glm::dvec3 helper = std::abs(sun.z) < 0.99 ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 1, 0);
    const glm::dvec3 right = glm::normalize(glm::cross(helper, sun));
    const glm::dvec3 up = glm::cross(sun, right);
    const glm::dvec3 axes[3] = {right, up, -sun};
    glm::dmat4 m(0.0);
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c)
            m[c][r] = axes[r][c] / radius;
        m[3][r] = -glm::dot(axes[r], centre) / radius;
    }
    m[3][3] = 1.0;
    return m;
}

/// GL objects of one render, deleted together.
struct GlObjects {
    std::vector<GLuint> buffers, textures, framebuffers, renderbuffers, arrays;
    ~GlObjects() {
        glDeleteVertexArrays(GLsizei(arrays.size()), arrays.data());
        glDeleteBuffers(GLsizei(buffers.size()), buffers.data());
        glDeleteTextures(GLsizei(textures.size()), textures.data());
        glDeleteFramebuffers(GLsizei(framebuffers.size()), framebuffers.data());
        glDeleteRenderbuffers(GLsizei(renderbuffers.size()), renderbuffers.data());
    }
    GLuint buffer() { return make(glGenBuffers, buffers); }
    GLuint texture() { return make(glGenTextures, textures); }
    GLuint framebuffer() { return make(glGenFramebuffers, framebuffers); }
    GLuint renderbuffer() { return make(glGenRenderbuffers, renderbuffers); }
    GLuint array() { return make(glGenVertexArrays, arrays); }

private:
    template <class Gen>
    GLuint make(Gen gen, std::vector<GLuint>& list) {
        GLuint id = 0;
        gen(1, &id);
        list.push_back(id);
        return id;
    }
};

/// A draw of one mesh: its range in the shared buffers.
struct DrawRange {
    GLsizei count = 0;
    std::size_t first_index = 0;
    GLint base_vertex = 0;
};

GLuint renderbuffer(GlObjects& gl, GLenum format, int samples, int width, int height) {
    const GLuint rb = gl.renderbuffer();
    glBindRenderbuffer(GL_RENDERBUFFER, rb);
    if (samples > 1)
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, width, height);
    else
        glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
    return rb;
}

void check_framebuffer(const char* what) {
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
        throw Error(std::string("render: the ") + what + " framebuffer is incomplete (status " +
                    std::to_string(status) + ")");
}

/// Reads colour attachment `index` of the bound read framebuffer, rows flipped to top-down.
template <class T>
void read_rows(int index, GLenum format, GLenum type, int channels, Plane<T>& out,
               std::vector<std::byte>& scratch) {
    const int w = out.width(), h = out.height();
    const std::size_t row_bytes = std::size_t(w) * channels * 4;
    scratch.resize(row_bytes * h);
    glReadBuffer(GLenum(GL_COLOR_ATTACHMENT0 + index));
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, w, h, format, type, scratch.data());
    static_assert(std::is_trivially_copyable_v<T>);
    for (int y = 0; y < h; ++y)
        std::memcpy(&out.at(0, y), scratch.data() + row_bytes * std::size_t(h - 1 - y), row_bytes);
}

} // namespace

EPix render_model(const Model& model, const RenderSettings& settings) {
    auto progress = [&](std::string_view line) {
        if (settings.progress)
            settings.progress(line);
    };
    const Camera& view = settings.camera;
    const int width = view.width(), height = view.height();
    if (width <= 0 || height <= 0)
        throw ParameterError("render: the image size must be positive");
    if (model.meshes.empty())
        throw ParameterError("render: the model has no triangles");

    const GlContext context;
    progress("OpenGL: " + context.renderer());
    GLint max_size = 0, max_samples = 1;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    if (width > max_size || height > max_size)
        throw LimitError("render: " + std::to_string(width) + "x" + std::to_string(height) +
                         " exceeds the driver's largest framebuffer, " + std::to_string(max_size));

    GlObjects gl;
    // One interleaved vertex buffer (position, normal, uv) and one index buffer for all meshes.
    std::vector<float> vertices;
    std::vector<std::uint32_t> indices;
    std::vector<DrawRange> ranges;
    for (const ModelMesh& mesh : model.meshes) {
        ranges.push_back(
            {GLsizei(mesh.indices.size()), indices.size(), GLint(vertices.size() / 8)});
        for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
            const glm::vec3 &p = mesh.positions[v], &n = mesh.normals[v];
            const glm::vec2& t = mesh.uvs[v];
            vertices.insert(vertices.end(), {p.x, p.y, p.z, n.x, n.y, n.z, t.x, t.y});
        }
        indices.insert(indices.end(), mesh.indices.begin(), mesh.indices.end());
    }
    const GLuint vao = gl.array();
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, gl.buffer());
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(float)), vertices.data(),
                 GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, gl.buffer());
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(std::uint32_t)),
                 indices.data(), GL_STATIC_DRAW);
    const GLsizei stride = 8 * sizeof(float);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(3 * sizeof(float)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(6 * sizeof(float)));
    auto draw = [&](std::size_t i) {
        const DrawRange& r = ranges[i];
        glDrawElementsBaseVertex(GL_TRIANGLES, r.count, GL_UNSIGNED_INT,
                                 reinterpret_cast<const void*>(r.first_index * 4), r.base_vertex);
    };

    const auto [near, far] = clip_range(model, view);
    const Camera camera(view.world_to_camera(), view.kind(), view.intrinsics(), width, height, near,
                        far);
    const glm::dmat4 world_to_clip = camera_to_clip(camera, near, far) * camera.world_to_camera();
    const bool ortho = camera.kind() == ProjectionKind::Orthographic;
    const glm::dvec3 forward = glm::normalize(glm::dvec3(camera.camera_to_world()[2]));
    const glm::dvec3 sun = sun_direction(settings.lighting);
    glDisable(GL_CULL_FACE); // models are two-sided
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);

    // The sun's depth map.
    double light_radius = 1;
    const glm::dmat4 light = world_to_light(model, sun, light_radius);
    const bool shadows = settings.lighting.shadows && sun.z > 0;
    const GLuint shadow_map = gl.texture();
    const int shadow_size = std::clamp(settings.shadow_map_size, 256, max_size);
    glBindTexture(GL_TEXTURE_2D, shadow_map);
    if (shadows) {
        progress("shadow map " + std::to_string(shadow_size) + "x" + std::to_string(shadow_size));
        glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT32F, shadow_size, shadow_size, 0,
                     GL_DEPTH_COMPONENT, GL_FLOAT, nullptr);
    } else {
        const float one = 1.0f;
        glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT32F, 1, 1, 0, GL_DEPTH_COMPONENT, GL_FLOAT,
                     &one);
    }
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_BORDER);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_BORDER);
    const float border[4] = {1, 1, 1, 1}; // outside the map is lit
    glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, border);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    if (shadows) {
        const GlProgram program("render_shadow.vert", "render_shadow.frag");
        const GLuint fbo = gl.framebuffer();
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_map, 0);
        glDrawBuffer(GL_NONE);
        glReadBuffer(GL_NONE);
        check_framebuffer("shadow");
        glViewport(0, 0, shadow_size, shadow_size);
        glClear(GL_DEPTH_BUFFER_BIT);
        glUseProgram(program.id());
        set_matrix(program.uniform("u_world_to_light"), light);
        // Offset by the slope so lit surfaces do not shadow themselves.
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(1.5f, 2.0f);
        for (std::size_t i = 0; i < ranges.size(); ++i)
            draw(i);
        glDisable(GL_POLYGON_OFFSET_FILL);
    }

    EPix epix(camera);
    epix.units = model.units;
    epix.object.emplace(width, height, 0u);
    epix.normal.emplace(width, height, glm::vec3(0.0f));
    for (const ModelMaterial& m : model.materials)
        epix.materials.add(m.name);
    for (const std::string& name : model.objects)
        epix.objects.add(name);
    std::vector<std::byte> scratch;

    // Geometry: exact values at pixel centres (one sample), depth written linearly so the depth
    // test keeps its precision across the whole range.
    {
        progress("geometry: depth, materials, objects, normals");
        const GlProgram program("render_ids.vert", "render_ids.frag");
        const GLuint fbo = gl.framebuffer();
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        const GLenum formats[4] = {GL_R32F, GL_R32UI, GL_R32UI, GL_RGBA32F};
        for (int i = 0; i < 4; ++i)
            glFramebufferRenderbuffer(GL_FRAMEBUFFER, GLenum(GL_COLOR_ATTACHMENT0 + i),
                                      GL_RENDERBUFFER,
                                      renderbuffer(gl, formats[i], 1, width, height));
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                  renderbuffer(gl, GL_DEPTH_COMPONENT32F, 1, width, height));
        const GLenum draw_buffers[4] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1,
                                        GL_COLOR_ATTACHMENT2, GL_COLOR_ATTACHMENT3};
        glDrawBuffers(4, draw_buffers);
        check_framebuffer("geometry");
        glViewport(0, 0, width, height);
        const float zero_f[4] = {0, 0, 0, 0};
        const GLuint zero_u[4] = {0, 0, 0, 0};
        glClearBufferfv(GL_COLOR, 0, zero_f);
        glClearBufferuiv(GL_COLOR, 1, zero_u);
        glClearBufferuiv(GL_COLOR, 2, zero_u);
        glClearBufferfv(GL_COLOR, 3, zero_f);
        glClear(GL_DEPTH_BUFFER_BIT);
        glUseProgram(program.id());
        set_matrix(program.uniform("u_world_to_clip"), world_to_clip);
        set_matrix(program.uniform("u_world_to_camera"), camera.world_to_camera());
        set_vec3(program.uniform("u_eye"), camera.eye());
        set_vec3(program.uniform("u_forward"), forward);
        glUniform1i(program.uniform("u_orthographic"), ortho ? 1 : 0);
        glUniform2f(program.uniform("u_depth_range"), float(near), float(far));
        const GLint material = program.uniform("u_material");
        const GLint object = program.uniform("u_object");
        for (std::size_t i = 0; i < ranges.size(); ++i) {
            glUniform1ui(material, model.meshes[i].material + 1);
            glUniform1ui(object, model.meshes[i].object + 1);
            draw(i);
        }
        read_rows(0, GL_RED, GL_FLOAT, 1, epix.depth, scratch);
        read_rows(1, GL_RED_INTEGER, GL_UNSIGNED_INT, 1, epix.material, scratch);
        read_rows(2, GL_RED_INTEGER, GL_UNSIGNED_INT, 1, *epix.object, scratch);
        Plane<Rgba> normals(width, height);
        read_rows(3, GL_RGBA, GL_FLOAT, 4, normals, scratch);
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const Rgba n = normals.at(x, y);
                epix.normal->at(x, y) = {n.r, n.g, n.b};
                if (epix.object->at(x, y) == 0)
                    epix.depth.at(x, y) = std::numeric_limits<float>::infinity();
            }
    }

    // Colour: the sky, then the lit model, multisampled and resolved.
    {
        const int samples = std::clamp(settings.colour_samples, 1, std::max(1, int(max_samples)));
        progress("colour: " + std::to_string(samples) + " samples per pixel" +
                 (shadows ? ", sun shadows" : ""));
        // Textures: sRGB-encoded, decoded to linear by the sampler; mip-mapped.
        std::vector<GLuint> textures;
        for (const ModelTexture& t : model.textures) {
            const GLuint id = gl.texture();
            glBindTexture(GL_TEXTURE_2D, id);
            glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
            // OpenGL's first row is v = 0, the bottom of the picture (Assimp's uv convention).
            const std::size_t row = std::size_t(t.width) * 4;
            std::vector<std::uint8_t> bottom_up(t.rgba.size());
            for (int y = 0; y < t.height; ++y)
                std::memcpy(bottom_up.data() + row * std::size_t(t.height - 1 - y),
                            t.rgba.data() + row * std::size_t(y), row);
            glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8_ALPHA8, t.width, t.height, 0, GL_RGBA,
                         GL_UNSIGNED_BYTE, bottom_up.data());
            glGenerateMipmap(GL_TEXTURE_2D);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
            textures.push_back(id);
        }
        const GLuint white = gl.texture();
        glBindTexture(GL_TEXTURE_2D, white);
        const std::uint8_t white_texel[4] = {255, 255, 255, 255};
        glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8_ALPHA8, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                     white_texel);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);

        const GLuint msaa = gl.framebuffer();
        glBindFramebuffer(GL_FRAMEBUFFER, msaa);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                  renderbuffer(gl, GL_RGBA16F, samples, width, height));
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                  renderbuffer(gl, GL_DEPTH_COMPONENT32F, samples, width, height));
        glDrawBuffer(GL_COLOR_ATTACHMENT0);
        check_framebuffer("colour");
        glViewport(0, 0, width, height);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

        {
            const GlProgram sky("render_sky.vert", "render_sky.frag");
            glUseProgram(sky.id());
            const Intrinsics& k = camera.intrinsics();
            glUniform4f(sky.uniform("u_intrinsics"), float(k.fx), float(k.fy), float(k.cx),
                        float(k.cy));
            glUniform2f(sky.uniform("u_size"), float(width), float(height));
            const glm::mat3 c2w(glm::dmat3(camera.camera_to_world()));
            glUniformMatrix3fv(sky.uniform("u_camera_to_world"), 1, GL_FALSE, glm::value_ptr(c2w));
            glUniform1i(sky.uniform("u_orthographic"), ortho ? 1 : 0);
            set_rgb(sky.uniform("u_zenith"), kZenith);
            set_rgb(sky.uniform("u_horizon"), kHorizon);
            glDisable(GL_DEPTH_TEST);
            glDepthMask(GL_FALSE);
            glDrawArrays(GL_TRIANGLES, 0, 3);
            glDepthMask(GL_TRUE);
            glEnable(GL_DEPTH_TEST);
        }

        const GlProgram program("render_colour.vert", "render_colour.frag");
        glUseProgram(program.id());
        set_matrix(program.uniform("u_world_to_clip"), world_to_clip);
        set_vec3(program.uniform("u_eye"), camera.eye());
        set_vec3(program.uniform("u_forward"), forward);
        glUniform1i(program.uniform("u_orthographic"), ortho ? 1 : 0);
        set_matrix(program.uniform("u_world_to_camera"), camera.world_to_camera());
        glUniform2f(program.uniform("u_depth_range"), float(near), float(far));
        set_vec3(program.uniform("u_sun_direction"), sun);
        set_rgb(program.uniform("u_sun"), kSun);
        set_rgb(program.uniform("u_ambient"), kAmbient);
        glUniform1i(program.uniform("u_shadows"), shadows ? 1 : 0);
        set_matrix(program.uniform("u_world_to_light"), light);
        glUniform1f(program.uniform("u_shadow_texel"), float(2.0 * light_radius / shadow_size));
        glUniform1i(program.uniform("u_texture"), 0);
        glUniform1i(program.uniform("u_shadow_map"), 1);
        glActiveTexture(GL_TEXTURE1);
        glBindTexture(GL_TEXTURE_2D, shadow_map);
        glActiveTexture(GL_TEXTURE0);
        const GLint base_colour = program.uniform("u_base_colour");
        for (std::size_t i = 0; i < ranges.size(); ++i) {
            const ModelMaterial& m = model.materials[model.meshes[i].material];
            glBindTexture(GL_TEXTURE_2D, m.texture >= 0 ? textures[std::size_t(m.texture)] : white);
            set_rgb(base_colour, m.base_colour);
            draw(i);
        }

        const GLuint resolved = gl.framebuffer();
        glBindFramebuffer(GL_FRAMEBUFFER, resolved);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                  renderbuffer(gl, GL_RGBA16F, 1, width, height));
        check_framebuffer("resolve");
        glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolved);
        glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT,
                          GL_NEAREST);
        glBindFramebuffer(GL_FRAMEBUFFER, resolved);
        read_rows(0, GL_RGBA, GL_FLOAT, 4, epix.colour, scratch);
    }
    if (const GLenum error = glGetError(); error != GL_NO_ERROR)
        throw Error("render: OpenGL error " + std::to_string(error));
    epix.validate("render");
    return epix;
}

} // namespace capriccio::render
