/* scene_gltf.cpp: glTF 2.0 (.gltf + .bin, .glb) -> glint scene, following
 * shared/scene-conventions.md the way the peer (shared/peers/gl-peer) reads it.
 *
 * tinygltf parses the file; this file walks the default scene and feeds the
 * result to the public builder calls (glint_scene_add_material, _add_mesh,
 * _add_light, _add_area_light, _set_camera, _set_settings), so glTF content is
 * validated by the same code as scenes built through the API. What tinygltf
 * does not check (accessor bounds, component types, node graph, extras) is
 * checked here before anything is read: malformed input gets an error code
 * and a message, never a crash.
 *
 * The only C++ in the library. tinygltf's parse tree and the temporary arrays
 * here use the C++ standard allocator, not the context's allocator (the
 * public header says so); std::bad_alloc becomes GLINT_ERROR_OUT_OF_MEMORY. */
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE /* textures are ignored: never read image files */
#include <tiny_gltf.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include <cstdlib>

#include "context.h"
#include "linalg.h"
#include "scene.h"

namespace {

using tinygltf::Value;

/* JSON nesting beyond this is refused before parsing: tinygltf converts
 * extras recursively, and a deeply nested file would overflow the stack. */
const int MAX_JSON_DEPTH = 256;

/* ------------------------------------------------------------ extras values */

enum class Got { absent, ok, bad };

const Value *member(const Value &o, const char *key)
{
    return o.IsObject() && o.Has(key) ? &o.Get(key) : nullptr;
}

/* o[key] as an array of at least n numbers */
Got get_numbers(const Value &o, const char *key, int n, double *out)
{
    const Value *v = member(o, key);
    if (!v)
        return Got::absent;
    if (!v->IsArray() || v->ArrayLen() < (size_t)n)
        return Got::bad;
    for (int i = 0; i < n; ++i) {
        if (!v->Get(i).IsNumber())
            return Got::bad;
        out[i] = v->Get(i).GetNumberAsDouble();
    }
    return Got::ok;
}

Got get_floats(const Value &o, const char *key, int n, float *out)
{
    double d[4];
    Got g = get_numbers(o, key, n, d);
    if (g == Got::ok)
        for (int i = 0; i < n; ++i)
            out[i] = (float)d[i];
    return g;
}

Got get_number(const Value &o, const char *key, double *out)
{
    const Value *v = member(o, key);
    if (!v)
        return Got::absent;
    if (!v->IsNumber())
        return Got::bad;
    *out = v->GetNumberAsDouble();
    return Got::ok;
}

Got get_bool(const Value &o, const char *key, bool *out)
{
    const Value *v = member(o, key);
    if (!v)
        return Got::absent;
    if (!v->IsBool())
        return Got::bad;
    *out = v->Get<bool>();
    return Got::ok;
}

/* ------------------------------------------------------------ small helpers */

struct M4 {
    double m[16];
};

M4 identity()
{
    M4 r = {};
    r.m[0] = r.m[5] = r.m[10] = r.m[15] = 1;
    return r;
}

void xform(const M4 &a, const double v[3], double w, float out[3])
{
    for (int i = 0; i < 3; ++i)
        out[i] = (float)(a.m[i] * v[0] + a.m[4 + i] * v[1] + a.m[8 + i] * v[2] + a.m[12 + i] * w);
}

void to_floats(const M4 &a, float out[16])
{
    for (int i = 0; i < 16; ++i)
        out[i] = (float)a.m[i];
}

/* tinygltf messages: one line per problem, often the same line many times
 * (once per animation channel...). One line, each distinct text once. */
std::string one_line(const std::string &text)
{
    std::vector<std::string> lines;
    std::vector<int> counts;
    size_t at = 0;
    while (at < text.size()) {
        size_t end = text.find('\n', at);
        if (end == std::string::npos)
            end = text.size();
        std::string line = text.substr(at, end - at);
        while (!line.empty() && (line.back() == ' ' || line.back() == '\r'))
            line.pop_back();
        at = end + 1;
        if (line.empty())
            continue;
        if (line.size() > 200) /* e.g. a whole data: URI quoted back */
            line = line.substr(0, 200) + "...";
        auto it = std::find(lines.begin(), lines.end(), line);
        if (it != lines.end()) {
            counts[it - lines.begin()]++;
        } else {
            lines.push_back(line);
            counts.push_back(1);
        }
    }
    std::string out;
    for (size_t i = 0; i < lines.size(); ++i) {
        out += (i ? "; " : "") + lines[i];
        if (counts[i] > 1)
            out += " (" + std::to_string(counts[i]) + " times)";
    }
    return out;
}

const char *type_name(int type)
{
    switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    case TINYGLTF_TYPE_MAT2: return "MAT2";
    case TINYGLTF_TYPE_MAT3: return "MAT3";
    case TINYGLTF_TYPE_MAT4: return "MAT4";
    }
    return "unknown type";
}

const char *component_name(int ct)
{
    switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return "byte";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "unsigned byte";
    case TINYGLTF_COMPONENT_TYPE_SHORT: return "short";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "unsigned short";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "unsigned int";
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return "float";
    }
    return "unknown component type";
}

/* One component at p; normalized integers map to [0,1] or [-1,1] (glTF 3.11). */
double component(const unsigned char *p, int ct, bool normalized)
{
    uint16_t u16;
    int16_t s16;
    uint32_t u32;
    float f;
    switch (ct) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: memcpy(&f, p, 4); return f;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? *p / 255.0 : *p;
    case TINYGLTF_COMPONENT_TYPE_BYTE:
        return normalized ? std::fmax(*(const int8_t *)p / 127.0, -1.0) : *(const int8_t *)p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        memcpy(&u16, p, 2);
        return normalized ? u16 / 65535.0 : u16;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
        memcpy(&s16, p, 2);
        return normalized ? std::fmax(s16 / 32767.0, -1.0) : s16;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: memcpy(&u32, p, 4); return u32;
    }
    return 0;
}

/* JSON nesting depth of n bytes exceeds limit? (brackets inside strings excluded) */
bool json_too_deep(const unsigned char *p, size_t n, int limit)
{
    int depth = 0;
    bool in_string = false;
    for (size_t i = 0; i < n; ++i) {
        unsigned char c = p[i];
        if (in_string) {
            if (c == '\\')
                ++i;
            else if (c == '"')
                in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            if (++depth > limit)
                return true;
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    return false;
}

/* Extensions that only change materials or textures, which glint reduces to
 * its own coefficients or ignores: a file requiring them still renders. */
bool ignorable_extension(const std::string &e)
{
    return e.rfind("KHR_materials_", 0) == 0 || e == "KHR_texture_transform" ||
           e == "KHR_texture_basisu" || e == "EXT_texture_webp" || e == "EXT_texture_avif";
}

/* ------------------------------------------------------------ file access
 * tinygltf reads external buffers through these. Without a base directory
 * (glint_scene_load_memory of JSON) nothing outside the input may be read;
 * with one, a URI resolves against it (tinygltf would also try the current
 * directory: never), and unless the context allows URIs outside
 * (glint_context_desc.allow_outside_uris) the file must lie in the base's
 * directory tree once both are resolved (realpath: "..", symbolic links),
 * and absolute paths and file: URIs are refused. The failures are
 * remembered to report GLINT_ERROR_IO and GLINT_ERROR_ACCESS. */

struct FsState {
    bool allow = false;
    bool confine = true;
    std::string base;
    std::string real_base; /* realpath(base) + "/", "" where it does not resolve */
    std::string denied; /* first path refused for want of a base directory */
    std::string refused, refused_why; /* first URI refused by the confinement */
    bool io_failed = false;
};

/* Why the confinement refuses uri (resolved to path), or nullptr. */
const char *confined_out(const FsState *fs, const std::string &uri, const std::string &path)
{
    if (uri.compare(0, 5, "file:") == 0)
        return "a file: URI";
    if (!uri.empty() && uri[0] == '/')
        return "an absolute path";
    char *real = realpath(path.c_str(), nullptr);
    if (!real)
        return nullptr; /* no such file: the read fails as any missing file does */
    const bool inside = !fs->real_base.empty() &&
                        std::strncmp(real, fs->real_base.c_str(), fs->real_base.size()) == 0;
    free(real);
    return inside ? nullptr : "it resolves outside that tree";
}

/* The URI tinygltf joined to the base into path, or false where path is
 * not under the base (another search path: the current directory). */
bool uri_of(const FsState *fs, const std::string &path, std::string *uri)
{
    if (path.compare(0, fs->base.size(), fs->base) != 0)
        return false;
    *uri = path.substr(fs->base.size());
    if (!uri->empty() && (*uri)[0] == '/' && (fs->base.empty() || fs->base.back() != '/'))
        uri->erase(0, 1); /* JoinPath's separator */
    return true;
}

bool fs_exists(const std::string &path, void *user)
{
    FsState *fs = static_cast<FsState *>(user);
    if (!fs->allow) {
        if (fs->denied.empty())
            fs->denied = path;
        return false;
    }
    if (fs->confine) {
        std::string uri;
        if (!uri_of(fs, path, &uri))
            return false;
        if (const char *why = confined_out(fs, uri, path)) {
            if (fs->refused.empty())
                fs->refused = uri, fs->refused_why = why;
            return false;
        }
    }
    if (tinygltf::FileExists(path, nullptr))
        return true;
    fs->io_failed = true;
    return false;
}

/* No ~ or $VAR. Where URIs may leave the scene's tree, an absolute path or
 * a file: URI names its file itself (tinygltf joined it to the base). */
std::string fs_expand(const std::string &path, void *user)
{
    const FsState *fs = static_cast<const FsState *>(user);
    std::string uri;
    if (fs->confine || !uri_of(fs, path, &uri))
        return path;
    if (uri.compare(0, 7, "file://") == 0)
        return uri.substr(7);
    return !uri.empty() && uri[0] == '/' ? uri : path;
}

bool fs_read(std::vector<unsigned char> *out, std::string *err, const std::string &path, void *user)
{
    if (tinygltf::ReadWholeFile(out, err, path, nullptr))
        return true;
    static_cast<FsState *>(user)->io_failed = true;
    return false;
}

bool fs_write(std::string *err, const std::string &, const std::vector<unsigned char> &, void *)
{
    if (err)
        *err = "glint does not write glTF files";
    return false;
}

bool ignore_image(tinygltf::Image *, const int, std::string *, std::string *, int, int,
                  const unsigned char *, int, void *)
{
    return true; /* textures are ignored */
}

/* ------------------------------------------------------------ the loader */

std::string strf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
std::string strf(const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return msg;
}

/* Sets a string for the rest of a block, restoring it after. */
class Scope
{
  public:
    Scope(std::string &var, std::string value) : var_(var), saved_(var) { var_ = std::move(value); }
    ~Scope() { var_ = saved_; }
    Scope(const Scope &) = delete;
    Scope &operator=(const Scope &) = delete;

  private:
    std::string &var_, saved_;
};

/* Sets scene->log_context for the builder calls in its block, so their
 * messages say where in the file the problem is. */
class LogContext
{
  public:
    LogContext(glint_scene *scene, std::string text) : s_(scene), text_(std::move(text))
    {
        s_->log_context = text_.c_str();
    }
    ~LogContext() { s_->log_context = nullptr; }
    LogContext(const LogContext &) = delete;
    LogContext &operator=(const LogContext &) = delete;

  private:
    glint_scene *s_;
    std::string text_;
};

class Loader
{
  public:
    Loader(glint_scene *scene, const char *name) : s(scene), name(name ? name : "<memory>") {}
    glint_result run(const void *data, size_t size, bool is_glb, const char *base_dir);

  private:
    glint_scene *s;
    std::string name;
    const tinygltf::Model *m = nullptr;
    bool quantized = false;         /* KHR_mesh_quantization: integer positions and normals */
    std::vector<int64_t> materials; /* glTF material -> glint material, -1: not added yet */
    int64_t default_material = -1;
    bool camera_set = false;
    uint32_t skipped_mode = 0, skipped_no_position = 0, truncated = 0, skipped_mask = 0;
    std::string where; /* what is being read ("mesh 2 ('x') primitive 0 (node 5)") */

    glint_result fail(glint_result code, const char *fmt, ...)
        __attribute__((format(printf, 3, 4)));
    void warn(const char *fmt, ...) __attribute__((format(printf, 2, 3)));
    /* "file.gltf" or "file.gltf: <where>": the front of every message */
    std::string here() const { return where.empty() ? name : name + ": " + where; }

    glint_result check_extensions();
    glint_result settings(const tinygltf::Scene &sc);
    glint_result check_nodes(const tinygltf::Scene &sc);
    glint_result node_matrix(int ni, M4 *out);
    glint_result visit(int ni, const M4 &world);
    glint_result primitive(int ni, int mi, int pi, const M4 &world);
    glint_result material(int mi, uint32_t *out);
    bool masked_out(int mi) const;
    glint_result light(int ni, const M4 &world);
    glint_result area_light(int ni, const Value &al, const M4 &world);
    glint_result camera(int ni, int ci, const M4 &world);
    glint_result view(int bv, size_t offset, size_t count, size_t elem, bool strided,
                      const char *what, const unsigned char **data, size_t *stride);
    template <class T> glint_result read(int ai, const char *what, int nc, std::vector<T> &out);
    glint_result accessor(int ai, const char *what, const tinygltf::Accessor **out);
};

glint_result Loader::fail(glint_result code, const char *fmt, ...)
{
    char msg[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return glint__fail(s->ctx, code, "%s: %s", here().c_str(), msg);
}

void Loader::warn(const char *fmt, ...)
{
    char msg[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    glint__warn(s->ctx, "%s: %s", here().c_str(), msg);
}

glint_result Loader::run(const void *data, size_t size, bool is_glb, const char *base_dir)
{
    const unsigned char *bytes = static_cast<const unsigned char *>(data);
    if (size == 0)
        return fail(GLINT_ERROR_PARSE, "empty input");
    if (size > UINT_MAX) /* tinygltf takes unsigned int sizes */
        return fail(GLINT_ERROR_TOO_LARGE, "%zu bytes: glTF input is limited to 4 GiB", size);
    size_t json_at = 0, json_len = size;
    if (is_glb && size >= 20) { /* the JSON chunk; tinygltf validates the container */
        uint32_t len;
        memcpy(&len, bytes + 12, 4);
        json_at = 20;
        json_len = std::min<size_t>(len, size - 20);
    }
    if (json_too_deep(bytes + json_at, json_len, MAX_JSON_DEPTH))
        return fail(GLINT_ERROR_PARSE, "JSON nested deeper than %d levels", MAX_JSON_DEPTH);

    FsState fs;
    fs.allow = base_dir != nullptr;
    fs.base = base_dir ? base_dir : "";
    fs.confine = !s->ctx->allow_outside_uris;
    if (base_dir) {
        if (char *real = realpath(base_dir, nullptr)) {
            fs.real_base = real;
            if (fs.real_base.empty() || fs.real_base.back() != '/')
                fs.real_base += '/';
            free(real);
        }
    }
    tinygltf::TinyGLTF gltf;
    gltf.SetImageLoader(ignore_image, nullptr);
    gltf.SetFsCallbacks(tinygltf::FsCallbacks{fs_exists, fs_expand, fs_read, fs_write, &fs});
    tinygltf::Model model;
    std::string err, warning;
    bool ok =
        is_glb ? gltf.LoadBinaryFromMemory(&model, &err, &warning, bytes, (unsigned)size, fs.base)
               : gltf.LoadASCIIFromString(&model, &err, &warning,
                                          reinterpret_cast<const char *>(bytes), (unsigned)size,
                                          fs.base);
    if (!warning.empty())
        warn("%s", one_line(warning).c_str());
    if (!ok) {
        if (!fs.refused.empty())
            return fail(GLINT_ERROR_ACCESS,
                        "buffer URI \"%s\" refused (%s): a glTF file reads only files in its own "
                        "directory tree (\"%s\") unless the context allows others "
                        "(glint_context_desc.allow_outside_uris, glint --allow-outside-uris)",
                        fs.refused.c_str(), fs.refused_why.c_str(), fs.base.c_str());
        if (!fs.denied.empty())
            return fail(GLINT_ERROR_IO,
                        "buffer URI \"%s\" is not a data: URI, and there is no base directory "
                        "to resolve it against (%s)",
                        fs.denied.c_str(), one_line(err).c_str());
        if (fs.io_failed)
            return fail(GLINT_ERROR_IO, "%s (base directory \"%s\")", one_line(err).c_str(),
                        fs.base.c_str());
        return fail(GLINT_ERROR_PARSE, "%s", one_line(err).c_str());
    }
    if (!err.empty()) /* tinygltf reports some problems without failing */
        warn("%s", one_line(err).c_str());
    m = &model;

    GLINT_TRY(check_extensions());
    if (m->scenes.empty())
        return fail(GLINT_ERROR_INVALID_SCENE, "the file has no scene");
    int si = m->defaultScene >= 0 ? m->defaultScene : 0;
    if (m->defaultScene < -1 || (size_t)si >= m->scenes.size())
        return fail(GLINT_ERROR_INVALID_SCENE, "default scene %d out of range (%zu scenes)",
                    m->defaultScene, m->scenes.size());
    const tinygltf::Scene &sc = m->scenes[si];
    GLINT_TRY(settings(sc));
    GLINT_TRY(check_nodes(sc));
    materials.assign(m->materials.size(), -1);
    for (int root : sc.nodes)
        GLINT_TRY(visit(root, identity()));

    if (skipped_mode)
        warn("%u point or line primitive(s) skipped: only triangles are drawn", skipped_mode);
    if (skipped_mask)
        warn("%u primitive(s) of alphaMode MASK below their alphaCutoff: not drawn", skipped_mask);
    if (skipped_no_position)
        warn("%u primitive(s) without POSITION skipped", skipped_no_position);
    if (truncated)
        warn("%u primitive(s) with a vertex or index count that is not a multiple of 3: the "
             "trailing ones were ignored",
             truncated);
    return GLINT_OK;
}

glint_result Loader::check_extensions()
{
    auto listed = [](const std::vector<std::string> &v, const char *e) {
        return std::find(v.begin(), v.end(), e) != v.end();
    };
    quantized = listed(m->extensionsUsed, "KHR_mesh_quantization") ||
                listed(m->extensionsRequired, "KHR_mesh_quantization");
    std::string ignored;
    for (const std::string &e : m->extensionsRequired) {
        if (e == "KHR_lights_punctual" || e == "KHR_mesh_quantization")
            continue;
        if (ignorable_extension(e)) {
            ignored += (ignored.empty() ? "" : ", ") + e;
            continue;
        }
        bool compression = e == "KHR_draco_mesh_compression" || e == "EXT_meshopt_compression";
        return fail(GLINT_ERROR_UNSUPPORTED, "required extension %s is not supported%s", e.c_str(),
                    compression ? " (compressed geometry cannot be decoded)" : "");
    }
    if (!ignored.empty())
        warn("required extension(s) %s ignored: they only affect materials or textures",
             ignored.c_str());
    return GLINT_OK;
}

/* scene.extras: ambient, infinite_viewer, shadows, specular */
glint_result Loader::settings(const tinygltf::Scene &sc)
{
    glint_scene_settings st = GLINT_SCENE_SETTINGS_INIT;
    if (get_floats(sc.extras, "ambient", 3, st.ambient) == Got::bad)
        return fail(GLINT_ERROR_INVALID_SCENE, "scene.extras.ambient must be [r, g, b]");
    bool infinite = false;
    if (get_bool(sc.extras, "infinite_viewer", &infinite) == Got::bad)
        return fail(GLINT_ERROR_INVALID_SCENE,
                    "scene.extras.infinite_viewer must be true or false");
    st.infinite_viewer = infinite;
    bool shadows = false;
    if (get_bool(sc.extras, "shadows", &shadows) == Got::bad)
        return fail(GLINT_ERROR_INVALID_SCENE, "scene.extras.shadows must be true or false");
    st.shadows = shadows;
    if (const Value *v = member(sc.extras, "specular")) {
        if (!v->IsString())
            return fail(GLINT_ERROR_INVALID_SCENE, "scene.extras.specular must be a string");
        const std::string &model = v->Get<std::string>();
        if (model == "phong")
            st.specular = GLINT_SPECULAR_MODEL_PHONG;
        else if (model != "blinn" && model != "blinn-phong")
            warn("scene.extras.specular \"%s\" unknown: Blinn-Phong used", model.c_str());
    }
    LogContext lc(s, name + ": scene extras");
    return glint_scene_set_settings(s, &st);
}

/* glTF node graphs are disjoint trees: every index in range, at most one
 * parent per node, no cycles. The walk relies on this to terminate. */
glint_result Loader::check_nodes(const tinygltf::Scene &sc)
{
    const size_t n = m->nodes.size();
    std::vector<int> parent(n, -1);
    for (size_t i = 0; i < n; ++i)
        for (int c : m->nodes[i].children) {
            if (c < 0 || (size_t)c >= n)
                return fail(GLINT_ERROR_INVALID_SCENE,
                            "node %zu: child %d out of range (%zu nodes)", i, c, n);
            if (parent[c] != -1)
                return fail(GLINT_ERROR_INVALID_SCENE,
                            "node %d is a child of two nodes (%d and %zu)", c, parent[c], i);
            parent[c] = (int)i;
        }
    /* with one parent each, a node not below a parentless node lies on a cycle */
    std::vector<char> reached(n, 0);
    std::vector<int> stack;
    for (size_t i = 0; i < n; ++i)
        if (parent[i] == -1)
            stack.push_back((int)i);
    while (!stack.empty()) {
        int i = stack.back();
        stack.pop_back();
        reached[i] = 1;
        for (int c : m->nodes[i].children)
            stack.push_back(c);
    }
    for (size_t i = 0; i < n; ++i)
        if (!reached[i])
            return fail(GLINT_ERROR_INVALID_SCENE, "node %zu is part of a cycle", i);
    for (int r : sc.nodes)
        if (r < 0 || (size_t)r >= n)
            return fail(GLINT_ERROR_INVALID_SCENE, "scene node %d out of range (%zu nodes)", r, n);
    return GLINT_OK;
}

/* The node's local matrix: matrix, or T * R * S. */
glint_result Loader::node_matrix(int ni, M4 *out)
{
    const tinygltf::Node &n = m->nodes[ni];
    M4 r = identity();
    if (!n.matrix.empty()) {
        if (n.matrix.size() != 16)
            return fail(GLINT_ERROR_INVALID_SCENE, "node %d: matrix has %zu elements, not 16", ni,
                        n.matrix.size());
        for (int i = 0; i < 16; ++i)
            r.m[i] = n.matrix[i];
        *out = r;
        return GLINT_OK;
    }
    if ((!n.rotation.empty() && n.rotation.size() != 4) ||
        (!n.scale.empty() && n.scale.size() != 3) ||
        (!n.translation.empty() && n.translation.size() != 3))
        return fail(GLINT_ERROR_INVALID_SCENE,
                    "node %d: rotation, scale or translation has the wrong number of elements", ni);
    double q[4] = {0, 0, 0, 1}, sc[3] = {1, 1, 1}, t[3] = {0, 0, 0};
    for (size_t i = 0; i < n.rotation.size(); ++i)
        q[i] = n.rotation[i];
    for (size_t i = 0; i < n.scale.size(); ++i)
        sc[i] = n.scale[i];
    for (size_t i = 0; i < n.translation.size(); ++i)
        t[i] = n.translation[i];
    double x = q[0], y = q[1], z = q[2], w = q[3];
    /* rotation matrix of the unit quaternion, column-major, as the peer builds it */
    double R[9] = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),
                   2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
                   2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y)};
    for (int c = 0; c < 3; ++c)
        for (int i = 0; i < 3; ++i)
            r.m[c * 4 + i] = R[c * 3 + i] * sc[c];
    for (int i = 0; i < 3; ++i)
        r.m[12 + i] = t[i];
    *out = r;
    return GLINT_OK;
}

/* Depth-first pre-order (the first camera met is the camera), with an
 * explicit stack: a long chain of nodes must not exhaust the C stack. */
glint_result Loader::visit(int root, const M4 &parent_world)
{
    struct Item {
        int node;
        M4 parent;
    };
    std::vector<Item> stack{{root, parent_world}};
    while (!stack.empty()) {
        Item it = stack.back();
        stack.pop_back();
        const int ni = it.node;
        const tinygltf::Node &n = m->nodes[ni];
        M4 local, world;
        GLINT_TRY(node_matrix(ni, &local));
        glint__mat4_mul(it.parent.m, local.m, world.m);
        if (n.mesh != -1) {
            if (n.mesh < 0 || (size_t)n.mesh >= m->meshes.size())
                return fail(GLINT_ERROR_INVALID_SCENE, "node %d: mesh %d out of range (%zu meshes)",
                            ni, n.mesh, m->meshes.size());
            for (size_t pi = 0; pi < m->meshes[n.mesh].primitives.size(); ++pi)
                GLINT_TRY(primitive(ni, n.mesh, (int)pi, world));
        }
        if (n.camera != -1)
            GLINT_TRY(camera(ni, n.camera, world));
        if (n.extensions.count("KHR_lights_punctual"))
            GLINT_TRY(light(ni, world));
        if (const Value *al = member(n.extras, "area_light"))
            GLINT_TRY(area_light(ni, *al, world));
        for (size_t c = n.children.size(); c-- > 0;)
            stack.push_back({n.children[c], world});
    }
    return GLINT_OK;
}

/* ------------------------------------------------------------ accessors */

/* count elements of elem bytes from offset into bufferView bv, all inside it
 * and inside its buffer. strided: the view's byteStride applies (not for
 * sparse data, which is tightly packed). */
glint_result Loader::view(int bv, size_t offset, size_t count, size_t elem, bool strided,
                          const char *what, const unsigned char **data, size_t *stride)
{
    if (bv < 0 || (size_t)bv >= m->bufferViews.size())
        return fail(GLINT_ERROR_INVALID_SCENE, "%s: bufferView %d out of range (%zu bufferViews)",
                    what, bv, m->bufferViews.size());
    const tinygltf::BufferView &v = m->bufferViews[bv];
    if (v.buffer < 0 || (size_t)v.buffer >= m->buffers.size())
        return fail(GLINT_ERROR_INVALID_SCENE,
                    "bufferView %d: buffer %d out of range (%zu buffers)", bv, v.buffer,
                    m->buffers.size());
    const std::vector<unsigned char> &b = m->buffers[v.buffer].data;
    if (v.byteOffset > b.size() || v.byteLength > b.size() - v.byteOffset)
        return fail(GLINT_ERROR_INVALID_SCENE,
                    "bufferView %d (offset %zu, length %zu) does not fit in buffer %d (%zu bytes)",
                    bv, v.byteOffset, v.byteLength, v.buffer, b.size());
    size_t st = strided && v.byteStride ? v.byteStride : elem;
    if (st < elem)
        return fail(GLINT_ERROR_INVALID_SCENE,
                    "%s: byteStride %zu of bufferView %d is smaller than an element (%zu bytes)",
                    what, st, bv, elem);
    if (count) {
        bool fits = offset <= v.byteLength && elem <= v.byteLength - offset &&
                    (count - 1) <= (v.byteLength - offset - elem) / st;
        if (!fits)
            return fail(GLINT_ERROR_INVALID_SCENE,
                        "%s: %zu elements of %zu bytes (stride %zu) from offset %zu overrun "
                        "bufferView %d (%zu bytes)",
                        what, count, elem, st, offset, bv, v.byteLength);
    }
    *data = b.data() + v.byteOffset + offset;
    *stride = st;
    return GLINT_OK;
}

glint_result Loader::accessor(int ai, const char *what, const tinygltf::Accessor **out)
{
    if (ai < 0 || (size_t)ai >= m->accessors.size())
        return fail(GLINT_ERROR_INVALID_SCENE, "%s accessor %d out of range (%zu accessors)", what,
                    ai, m->accessors.size());
    *out = &m->accessors[ai];
    return GLINT_OK;
}

/* Accessor ai (type and component type already checked by the caller) as
 * nc values per element, sparse substitution applied. */
template <class T> glint_result Loader::read(int ai, const char *what, int nc, std::vector<T> &out)
{
    const tinygltf::Accessor &a = m->accessors[ai];
    const int ct = a.componentType;
    const size_t cs = (size_t)tinygltf::GetComponentSizeInBytes(ct), elem = cs * nc;
    char label[96];
    snprintf(label, sizeof label, "%s accessor %d", what, ai);
    if (a.count > UINT32_MAX)
        return fail(GLINT_ERROR_TOO_LARGE, "%s has %zu elements", label, a.count);
    const unsigned char *p = nullptr;
    size_t stride = 0;
    if (a.bufferView != -1) /* bounds first: count is only trusted once it fits the data */
        GLINT_TRY(view(a.bufferView, a.byteOffset, a.count, elem, true, label, &p, &stride));
    out.assign(a.count * nc, T(0)); /* no bufferView: zeros (glTF 3.6.2.3) */
    if (p) {
        for (size_t i = 0; i < a.count; ++i)
            for (int c = 0; c < nc; ++c)
                out[i * nc + c] = (T)component(p + i * stride + c * cs, ct, a.normalized);
    }
    if (a.sparse.isSparse) {
        const auto &sp = a.sparse;
        const int ict = sp.indices.componentType;
        if (sp.count < 1 || (size_t)sp.count > a.count)
            return fail(GLINT_ERROR_INVALID_SCENE, "%s: sparse count %d out of range (1..%zu)",
                        label, sp.count, a.count);
        if (ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
            ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            ict != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            return fail(GLINT_ERROR_INVALID_SCENE,
                        "%s: sparse indices must be unsigned byte, short or int", label);
        if (sp.indices.byteOffset < 0 || sp.values.byteOffset < 0)
            return fail(GLINT_ERROR_INVALID_SCENE, "%s: negative sparse byteOffset", label);
        const size_t ics = (size_t)tinygltf::GetComponentSizeInBytes(ict);
        const unsigned char *ip, *vp;
        size_t is, vs;
        GLINT_TRY(view(sp.indices.bufferView, sp.indices.byteOffset, sp.count, ics, false, label,
                       &ip, &is));
        GLINT_TRY(view(sp.values.bufferView, sp.values.byteOffset, sp.count, elem, false, label,
                       &vp, &vs));
        for (size_t k = 0; k < (size_t)sp.count; ++k) {
            size_t i = (size_t)component(ip + k * is, ict, false);
            if (i >= a.count)
                return fail(GLINT_ERROR_INVALID_SCENE, "%s: sparse index %zu out of range (%zu)",
                            label, i, a.count);
            for (int c = 0; c < nc; ++c)
                out[i * nc + c] = (T)component(vp + k * vs + c * cs, ct, a.normalized);
        }
    }
    return GLINT_OK;
}

/* ------------------------------------------------------------ primitives */

glint_result Loader::primitive(int ni, int mi, int pi, const M4 &world)
{
    const tinygltf::Mesh &mesh = m->meshes[mi];
    const tinygltf::Primitive &p = mesh.primitives[pi];
    Scope sc(where, strf("mesh %d ('%s') primitive %d (node %d)", mi, mesh.name.c_str(), pi, ni));
    const int mode = p.mode == -1 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    if (mode >= TINYGLTF_MODE_POINTS && mode <= TINYGLTF_MODE_LINE_STRIP) {
        skipped_mode++;
        return GLINT_OK;
    }
    if (mode < TINYGLTF_MODE_TRIANGLES || mode > TINYGLTF_MODE_TRIANGLE_FAN)
        return fail(GLINT_ERROR_INVALID_SCENE, "unknown mode %d", mode);
    auto pos = p.attributes.find("POSITION");
    if (pos == p.attributes.end()) {
        skipped_no_position++;
        return GLINT_OK;
    }
    auto integer = [](int ct) {
        return ct == TINYGLTF_COMPONENT_TYPE_BYTE || ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
               ct == TINYGLTF_COMPONENT_TYPE_SHORT || ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    };

    const tinygltf::Accessor *a;
    GLINT_TRY(accessor(pos->second, "POSITION", &a));
    if (a->type != TINYGLTF_TYPE_VEC3 || !(a->componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                                           (quantized && integer(a->componentType))))
        return fail(GLINT_ERROR_INVALID_SCENE,
                    "POSITION accessor %d is %s of %s, not VEC3 of float%s", pos->second,
                    type_name(a->type), component_name(a->componentType),
                    quantized ? " or of 8/16-bit integers" : "");
    std::vector<float> positions, normals, colors;
    GLINT_TRY(read(pos->second, "POSITION", 3, positions));
    const size_t nv = a->count;

    auto nrm = p.attributes.find("NORMAL");
    if (nrm != p.attributes.end()) {
        GLINT_TRY(accessor(nrm->second, "NORMAL", &a));
        bool q = quantized && a->normalized &&
                 (a->componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
                  a->componentType == TINYGLTF_COMPONENT_TYPE_SHORT);
        if (a->type != TINYGLTF_TYPE_VEC3 ||
            !(a->componentType == TINYGLTF_COMPONENT_TYPE_FLOAT || q))
            return fail(GLINT_ERROR_INVALID_SCENE,
                        "NORMAL accessor %d is %s of %s, not VEC3 of float", nrm->second,
                        type_name(a->type), component_name(a->componentType));
        if (a->count != nv)
            return fail(GLINT_ERROR_INVALID_SCENE, "%zu normals for %zu positions", a->count, nv);
        GLINT_TRY(read(nrm->second, "NORMAL", 3, normals));
    }
    auto col = p.attributes.find("COLOR_0");
    if (col != p.attributes.end()) {
        GLINT_TRY(accessor(col->second, "COLOR_0", &a));
        const int ct = a->componentType;
        bool ok_type = a->type == TINYGLTF_TYPE_VEC3 || a->type == TINYGLTF_TYPE_VEC4;
        bool ok_ct = ct == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                     (a->normalized && (ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                                        ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT));
        if (!ok_type || !ok_ct)
            return fail(GLINT_ERROR_INVALID_SCENE,
                        "COLOR_0 accessor %d is %s of %s%s, not VEC3/VEC4 "
                        "of float or normalized unsigned byte/short",
                        col->second, type_name(a->type), component_name(ct),
                        a->normalized ? " (normalized)" : "");
        if (a->count != nv)
            return fail(GLINT_ERROR_INVALID_SCENE, "%zu colours for %zu positions", a->count, nv);
        const int nc = a->type == TINYGLTF_TYPE_VEC4 ? 4 : 3;
        GLINT_TRY(read(col->second, "COLOR_0", nc, colors));
        if (nc == 4) /* alpha ignored */
            for (size_t i = 0; i < nv; ++i)
                for (int c = 0; c < 3; ++c)
                    colors[i * 3 + c] = colors[i * 4 + c];
    }

    /* The vertex sequence (indices, or 0..n-1) -> triangles. */
    std::vector<uint32_t> seq, tris;
    const bool indexed = p.indices >= 0;
    if (indexed) {
        GLINT_TRY(accessor(p.indices, "indices", &a));
        const int ct = a->componentType;
        if (a->type != TINYGLTF_TYPE_SCALAR || !(ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                                                 ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
                                                 ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
            return fail(GLINT_ERROR_INVALID_SCENE,
                        "indices accessor %d is %s of %s, not SCALAR of "
                        "unsigned byte, short or int",
                        p.indices, type_name(a->type), component_name(ct));
        GLINT_TRY(read(p.indices, "indices", 1, seq));
    }
    const size_t n = indexed ? seq.size() : nv;
    auto at = [&](size_t i) { return indexed ? seq[i] : (uint32_t)i; };
    uint32_t vertex_count = (uint32_t)nv;
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (n % 3)
            truncated++;
        if (indexed)
            seq.resize(n - n % 3);
        else
            vertex_count -= (uint32_t)(n % 3);
    } else {
        /* glTF 3.7.2.1: strip p_i = {v_i, v_{i+1+i%2}, v_{i+2-i%2}},
         * fan p_i = {v_{i+1}, v_{i+2}, v_0}: both keep the winding of the first */
        for (size_t i = 0; i + 2 < n; ++i) {
            if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
                tris.push_back(at(i));
                tris.push_back(at(i + 1 + i % 2));
                tris.push_back(at(i + 2 - i % 2));
            } else {
                tris.push_back(at(i + 1));
                tris.push_back(at(i + 2));
                tris.push_back(at(0));
            }
        }
    }
    const std::vector<uint32_t> &index_list = mode == TINYGLTF_MODE_TRIANGLES ? seq : tris;
    const bool use_indices = indexed || mode != TINYGLTF_MODE_TRIANGLES;
    if (index_list.size() > UINT32_MAX)
        return fail(GLINT_ERROR_TOO_LARGE, "%zu indices", index_list.size());

    glint_mesh_desc d = GLINT_MESH_DESC_INIT;
    if (masked_out(p.material)) { /* alphaMode MASK below its cutoff: not drawn */
        skipped_mask++;
        return GLINT_OK;
    }
    GLINT_TRY(material(p.material, &d.material));
    float transform[16];
    to_floats(world, transform);
    d.vertex_count = vertex_count;
    d.positions = positions.data();
    d.normals = normals.empty() ? nullptr : normals.data();
    d.colors = colors.empty() ? nullptr : colors.data();
    d.index_count = use_indices ? (uint32_t)index_list.size() : 0;
    /* a non-NULL pointer even for zero indices: NULL would mean non-indexed */
    static const uint32_t no_index = 0;
    d.indices = use_indices ? (index_list.empty() ? &no_index : index_list.data()) : nullptr;
    d.transform = transform;
    LogContext lc(s, here());
    return glint_scene_add_mesh(s, &d);
}

/* The conventions' MASK rule: a MASK material whose base colour alpha is
 * below its alphaCutoff draws its primitives not at all (at or above it:
 * opaque, as any material). */
bool Loader::masked_out(int mi) const
{
    if (mi < 0 || (size_t)mi >= m->materials.size())
        return false;
    const tinygltf::Material &mat = m->materials[mi];
    const auto &f = mat.pbrMetallicRoughness.baseColorFactor;
    const double alpha = f.size() == 4 ? f[3] : 1.0;
    return mat.alphaMode == "MASK" && alpha < mat.alphaCutoff;
}

/* glTF material mi (-1: none) -> glint material, added on first use. */
glint_result Loader::material(int mi, uint32_t *out)
{
    if (mi == -1) {
        if (default_material < 0) {
            glint_material_desc d = GLINT_MATERIAL_DESC_INIT;
            for (int i = 0; i < 3; ++i) {
                d.ka[i] = d.kd[i] = 0.8f;
                d.ks[i] = 0.04f;
            }
            d.ns = 32;
            uint32_t idx;
            LogContext lc(s, name + ": default material");
            GLINT_TRY(glint_scene_add_material(s, &d, &idx));
            default_material = idx;
        }
        *out = (uint32_t)default_material;
        return GLINT_OK;
    }
    if (mi < 0 || (size_t)mi >= m->materials.size())
        return fail(GLINT_ERROR_INVALID_SCENE, "material %d out of range (%zu materials)", mi,
                    m->materials.size());
    if (materials[mi] >= 0) {
        *out = (uint32_t)materials[mi];
        return GLINT_OK;
    }
    const tinygltf::Material &mat = m->materials[mi];
    Scope sc(where, strf("material %d ('%s')", mi, mat.name.c_str()));
    const auto &pbr = mat.pbrMetallicRoughness; /* tinygltf fills the spec defaults */
    double base[4] = {1, 1, 1, 1};
    for (size_t i = 0; i < 4 && i < pbr.baseColorFactor.size(); ++i)
        base[i] = pbr.baseColorFactor[i];
    const double met = pbr.metallicFactor, alpha = pbr.roughnessFactor * pbr.roughnessFactor;
    glint_material_desc d = GLINT_MATERIAL_DESC_INIT;
    for (int i = 0; i < 3; ++i) {
        d.kd[i] = d.ka[i] = (float)(base[i] * (1 - met));
        d.ks[i] = (float)(0.04 * (1 - met) + base[i] * met);
    }
    d.ns = (float)(alpha > 0 ? std::fmin(4096.0, std::fmax(1.0, 2 / (alpha * alpha) - 2)) : 4096.0);
    /* kt: KHR_materials_transmission's factor (default 0), else 1 - alpha
     * under BLEND (the conventions) */
    d.kt = mat.alphaMode == "BLEND" ? (float)(1 - base[3]) : 0.f;
    auto tr = mat.extensions.find("KHR_materials_transmission");
    if (tr != mat.extensions.end()) {
        double v = 0;
        Got got = get_number(tr->second, "transmissionFactor", &v);
        if (got == Got::bad)
            return fail(GLINT_ERROR_INVALID_SCENE,
                        "malformed KHR_materials_transmission.transmissionFactor (a number)");
        d.kt = got == Got::ok ? (float)v : 0.f;
        d.frost = (float)pbr.roughnessFactor; /* the conventions' default frost */
    }
    /* ior and thickness: KHR_materials_ior / _volume, for extras.phong to override */
    const struct {
        const char *ext, *key;
        float *out;
    } from_ext[] = {{"KHR_materials_ior", "ior", &d.ior},
                    {"KHR_materials_volume", "thicknessFactor", &d.thickness}};
    for (const auto &fe : from_ext) {
        auto e = mat.extensions.find(fe.ext);
        double v = 0;
        if (e == mat.extensions.end())
            continue;
        Got got = get_number(e->second, fe.key, &v);
        if (got == Got::bad)
            return fail(GLINT_ERROR_INVALID_SCENE, "malformed %s.%s (a number)", fe.ext, fe.key);
        if (got == Got::ok)
            *fe.out = (float)v;
    }
    d.double_sided = mat.doubleSided;
    if (const Value *ph = member(mat.extras, "phong")) {
        /* each key optional; a kd given without ka sets ka too */
        const char *bad = nullptr;
        if (!ph->IsObject())
            bad = "phong";
        Got ka = get_floats(*ph, "ka", 3, d.ka);
        Got kd = get_floats(*ph, "kd", 3, d.kd);
        if (kd == Got::ok && ka == Got::absent)
            memcpy(d.ka, d.kd, sizeof d.ka);
        double v;
        bool fresnel = false;
        Got ns = get_number(*ph, "ns", &v);
        if (ns == Got::ok)
            d.ns = (float)v;
        Got kt = get_number(*ph, "kt", &v);
        if (kt == Got::ok)
            d.kt = (float)v;
        Got fr = get_bool(*ph, "fresnel", &fresnel);
        d.fresnel = fresnel;
        const struct {
            const char *key;
            float *out;
        } glass[] = {{"ior", &d.ior}, {"thickness", &d.thickness}, {"frost", &d.frost}};
        const char *bad_glass = nullptr;
        for (const auto &g : glass) {
            Got got = get_number(*ph, g.key, &v);
            if (got == Got::ok)
                *g.out = (float)v;
            else if (got == Got::bad && !bad_glass)
                bad_glass = g.key;
        }
        if (ka == Got::bad)
            bad = "phong.ka ([r, g, b])";
        else if (kd == Got::bad)
            bad = "phong.kd ([r, g, b])";
        else if (get_floats(*ph, "ks", 3, d.ks) == Got::bad)
            bad = "phong.ks ([r, g, b])";
        else if (ns == Got::bad)
            bad = "phong.ns (a number)";
        else if (kt == Got::bad)
            bad = "phong.kt (a number)";
        else if (fr == Got::bad)
            bad = "phong.fresnel (true or false)";
        if (bad)
            return fail(GLINT_ERROR_INVALID_SCENE, "malformed extras.%s", bad);
        if (bad_glass)
            return fail(GLINT_ERROR_INVALID_SCENE, "malformed extras.phong.%s (a number)",
                        bad_glass);
    }
    uint32_t idx;
    LogContext lc(s, here());
    GLINT_TRY(glint_scene_add_material(s, &d, &idx));
    materials[mi] = idx;
    *out = idx;
    return GLINT_OK;
}

/* ------------------------------------------------------------ lights, camera */

glint_result Loader::light(int ni, const M4 &world)
{
    const Value &ext = m->nodes[ni].extensions.at("KHR_lights_punctual");
    const Value *li = member(ext, "light");
    if (!li || !li->IsNumber() || li->GetNumberAsDouble() != std::floor(li->GetNumberAsDouble()))
        return fail(GLINT_ERROR_INVALID_SCENE, "node %d: KHR_lights_punctual without a light index",
                    ni);
    const double index = li->GetNumberAsDouble();
    if (index < 0 || index >= (double)m->lights.size())
        return fail(GLINT_ERROR_INVALID_SCENE, "node %d: light %g out of range (%zu lights)", ni,
                    index, m->lights.size());
    const int l_index = (int)index;
    const tinygltf::Light &l = m->lights[l_index];
    Scope sc(where, strf("light %d ('%s') at node %d", l_index, l.name.c_str(), ni));
    glint_light_desc d = GLINT_LIGHT_DESC_INIT;
    if (l.type == "point")
        d.type = GLINT_LIGHT_TYPE_POINT;
    else if (l.type == "spot")
        d.type = GLINT_LIGHT_TYPE_SPOT;
    else if (l.type == "directional")
        d.type = GLINT_LIGHT_TYPE_DIRECTIONAL;
    else
        return fail(GLINT_ERROR_INVALID_SCENE, "unknown type \"%s\"", l.type.c_str());
    const double origin[3] = {0, 0, 0}, down[3] = {0, 0, -1};
    xform(world, origin, 1, d.position);
    xform(world, down, 0, d.direction);
    d.intensity = (float)l.intensity;
    if (!l.color.empty()) {
        if (l.color.size() != 3)
            return fail(GLINT_ERROR_INVALID_SCENE, "color has %zu components, not 3",
                        l.color.size());
        for (int i = 0; i < 3; ++i)
            d.color[i] = (float)l.color[i];
        if (d.color[0] == 0 && d.color[1] == 0 && d.color[2] == 0)
            d.intensity = 0; /* a zero colour in the desc would mean white */
    }
    d.range = (float)l.range;
    switch (get_floats(l.extras, "attenuation", 3, d.a)) {
    case Got::ok: d.attenuation = GLINT_ATTENUATION_EMPIRICAL; break;
    case Got::bad:
        return fail(GLINT_ERROR_INVALID_SCENE, "extras.attenuation must be [a0, a1, a2]");
    case Got::absent:
        d.attenuation = GLINT_ATTENUATION_DEFAULT; /* by range */
        break;
    }
    if (d.type == GLINT_LIGHT_TYPE_SPOT) {
        d.inner_cone = (float)l.spot.innerConeAngle;
        d.outer_cone = (float)l.spot.outerConeAngle;
        double p;
        Got w = get_number(l.extras, "warn_exponent", &p);
        if (w == Got::absent) /* the peer's fallback: on the spot object */
            w = get_number(l.spot.extras, "warn_exponent", &p);
        if (w == Got::bad)
            return fail(GLINT_ERROR_INVALID_SCENE, "warn_exponent must be a number");
        d.warn = w == Got::ok;
        d.warn_exponent = w == Got::ok ? (float)p : 0.f;
    }
    bool casts = false;
    if (get_bool(l.extras, "shadows", &casts) == Got::bad)
        return fail(GLINT_ERROR_INVALID_SCENE, "extras.shadows must be true or false");
    d.shadows = casts;
    LogContext lc(s, here());
    return glint_scene_add_light(s, &d);
}

/* node extras.area_light = {size: [sx, sy], samples: [nx, ny], color, intensity, shadows} */
glint_result Loader::area_light(int ni, const Value &al, const M4 &world)
{
    Scope sc(where, strf("area light at node %d", ni));
    glint_area_light_desc d = GLINT_AREA_LIGHT_DESC_INIT;
    double samples[2] = {1, 1}, intensity = 1;
    Got size = get_floats(al, "size", 2, d.extent);
    Got smp = get_numbers(al, "samples", 2, samples);
    Got color = get_floats(al, "color", 3, d.color);
    Got in = get_number(al, "intensity", &intensity);
    bool casts = false;
    const Got sh = get_bool(al, "shadows", &casts);
    for (int i = 0; i < 2; ++i)
        if (!(samples[i] >= 0 && samples[i] <= UINT32_MAX && samples[i] == std::floor(samples[i])))
            smp = Got::bad;
    if (!al.IsObject() || size == Got::bad || smp == Got::bad || color == Got::bad ||
        in == Got::bad || sh == Got::bad)
        return fail(GLINT_ERROR_INVALID_SCENE,
                    "malformed extras.area_light (expected {\"size\": [sx, sy], "
                    "\"samples\": [nx, ny], \"color\": [r, g, b], \"intensity\": x, "
                    "\"shadows\": true or false})");
    d.shadows = casts;
    d.samples[0] = (uint32_t)samples[0];
    d.samples[1] = (uint32_t)samples[1];
    d.intensity = (float)intensity;
    if (color == Got::ok && d.color[0] == 0 && d.color[1] == 0 && d.color[2] == 0)
        d.intensity = 0; /* a zero colour in the desc would mean white */
    float transform[16];
    to_floats(world, transform);
    d.transform = transform;
    LogContext lc(s, here());
    return glint_scene_add_area_light(s, &d);
}

/* The first camera met depth-first; aspectRatio is ignored (the image sets it). */
glint_result Loader::camera(int ni, int ci, const M4 &world)
{
    if (ci < 0 || (size_t)ci >= m->cameras.size())
        return fail(GLINT_ERROR_INVALID_SCENE, "node %d: camera %d out of range (%zu cameras)", ni,
                    ci, m->cameras.size());
    if (camera_set)
        return GLINT_OK;
    const tinygltf::Camera &c = m->cameras[ci];
    glint_camera_desc d = GLINT_CAMERA_DESC_INIT;
    float transform[16];
    to_floats(world, transform);
    d.transform = transform;
    if (c.type == "orthographic") {
        d.type = GLINT_CAMERA_TYPE_ORTHOGRAPHIC;
        d.ymag = (float)c.orthographic.ymag;
        d.znear = (float)c.orthographic.znear;
        d.zfar = (float)c.orthographic.zfar;
    } else {
        d.type = GLINT_CAMERA_TYPE_PERSPECTIVE;
        d.yfov = (float)c.perspective.yfov;
        d.znear = (float)c.perspective.znear;
        d.zfar = (float)c.perspective.zfar;
    }
    Scope sc(where, strf("camera %d ('%s') at node %d", ci, c.name.c_str(), ni));
    LogContext lc(s, here());
    GLINT_TRY(glint_scene_set_camera(s, &d));
    camera_set = true;
    return GLINT_OK;
}

} // namespace

extern "C" glint_result glint__gltf_load(glint_scene *scene, const void *data, size_t size,
                                         bool is_glb, const char *base_dir, const char *name)
{
    const glint_context *ctx = scene->ctx;
    const char *label = name ? name : "<memory>";
    try {
        Loader loader(scene, label);
        return loader.run(data, size, is_glb, base_dir);
    } catch (const std::bad_alloc &) {
        scene->log_context = nullptr;
        return glint__fail(ctx, GLINT_ERROR_OUT_OF_MEMORY, "%s: out of memory while loading",
                           label);
    } catch (const std::exception &e) {
        /* nlohmann::json and the standard library throw on malformed input */
        scene->log_context = nullptr;
        return glint__fail(ctx, GLINT_ERROR_PARSE, "%s: %s", label, e.what());
    } catch (...) {
        scene->log_context = nullptr;
        return glint__fail(ctx, GLINT_ERROR_INTERNAL, "%s: unexpected exception", label);
    }
}
