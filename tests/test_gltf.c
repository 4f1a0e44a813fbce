/* test_gltf.c: the glTF loader (host/scene_gltf.cpp): every model under
 * $GLINT_SHARED/models loads or fails cleanly, specific models give the
 * geometry the conventions say, malformed input built in memory gets the
 * right error code, and the extras of the conventions convert as specified.
 * usage: test_gltf [FILTER]   (cmocka test-name pattern)
 * GLINT_SHARED: the shared folder (default ../shared); model tests are
 * skipped when its models/ folder is absent. */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "util.h"

static test_env *env;
static glint_scene *scene; /* loaded by the test, destroyed by teardown */

static int setup(void **state)
{
    env = *state;
    test_env_clear(env);
    scene = NULL;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    glint_scene_destroy(scene);
    scene = NULL;
    return 0;
}


static glint_scene_info info(void)
{
    glint_scene_info i = GLINT_SCENE_INFO_INIT;
    assert_int_equal(glint_scene_get_info(scene, &i), GLINT_OK);
    return i;
}

/* ------------------------------------------------------------ models */

static const char *models_dir(void)
{
    static char dir[4096];
    const char *shared = getenv("GLINT_SHARED");
    snprintf(dir, sizeof dir, "%s/models", shared && *shared ? shared : "../shared");
    return dir;
}

/* Path of a model file (relative to models/); skips the test when absent. */
static const char *model(const char *rel)
{
    static char path[8192];
    snprintf(path, sizeof path, "%s/%s", models_dir(), rel);
    struct stat st;
    if (stat(path, &st) != 0) {
        print_message("  %s not found: skipped\n", path);
        skip();
    }
    return path;
}

static void load_model(const char *rel)
{
    const char *path = model(rel);
    glint_result r = glint_scene_load_file(env->ctx, path, &scene);
    if (r != GLINT_OK)
        fail_msg("%s: %s: %s", rel, glint_result_name(r), env->last_error);
}

static unsigned char *read_all(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *d = malloc(n > 0 ? (size_t)n : 1);
    assert_non_null(d);
    assert_int_equal(fread(d, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    *size = (size_t)n;
    return d;
}

typedef struct path_list {
    char **paths;
    size_t n, cap;
} path_list;

static void find_models(const char *dir, path_list *out)
{
    DIR *d = opendir(dir);
    if (!d)
        return;
    struct dirent *e;
    while ((e = readdir(d))) {
        if (e->d_name[0] == '.')
            continue;
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        struct stat st;
        if (stat(path, &st) != 0)
            continue;
        size_t len = strlen(e->d_name);
        if (S_ISDIR(st.st_mode)) {
            find_models(path, out);
        } else if ((len > 5 && !strcmp(e->d_name + len - 5, ".gltf")) ||
                   (len > 4 && !strcmp(e->d_name + len - 4, ".glb"))) {
            if (out->n == out->cap) {
                out->cap = out->cap ? out->cap * 2 : 64;
                out->paths = realloc(out->paths, out->cap * sizeof *out->paths);
                assert_non_null(out->paths);
            }
            out->paths[out->n++] = strdup(path);
        }
    }
    closedir(d);
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Every model loads, or fails with one of glint's codes and a message. */
static void test_all_models(void **state)
{
    (void)state;
    path_list list = {0};
    find_models(models_dir(), &list);
    if (list.n == 0) {
        print_message("  no models under %s: skipped\n", models_dir());
        skip();
    }
    qsort(list.paths, list.n, sizeof *list.paths, by_name);
    size_t loaded = 0, prefix = strlen(models_dir()) + 1;
    for (size_t i = 0; i < list.n; ++i) {
        test_env_clear(env);
        glint_scene *s = NULL;
        glint_result r = glint_scene_load_file(env->ctx, list.paths[i], &s);
        if (r == GLINT_OK) {
            glint_scene_info in = GLINT_SCENE_INFO_INIT;
            assert_int_equal(glint_scene_get_info(s, &in), GLINT_OK);
            print_message("  %-50s OK: %u triangles, %u vertices, %u lights, %u materials%s\n",
                          list.paths[i] + prefix, in.triangles, in.vertices, in.lights,
                          in.materials, env->warnings ? " (warnings)" : "");
            loaded++;
        } else {
            print_message("  %-50s %s: %s\n", list.paths[i] + prefix, glint_result_name(r),
                          env->last_error);
            assert_null(s);
            assert_in_range(r, GLINT_ERROR_INVALID_ARGUMENT, GLINT_ERROR_TOO_LARGE);
            assert_int_not_equal(r, GLINT_ERROR_OUT_OF_MEMORY);
            assert_int_equal(env->last_code, r);
            assert_true(env->last_error[0] != 0);
        }
        glint_scene_destroy(s);
        free(list.paths[i]);
    }
    free(list.paths);
    print_message("  %zu of %zu models loaded\n", loaded, list.n);
}

static void test_box(void **state)
{
    (void)state;
    load_model("Box/Box.gltf");
    glint_scene_info i = info();
    assert_int_equal(i.triangles, 12);
    assert_int_equal(i.vertices, 24);
    assert_int_equal(i.materials, 1);
    assert_int_equal(env->warnings, 0);
    assert_near(i.bounds_min[0], -0.5f);
    assert_near(i.bounds_max[2], 0.5f);
    /* material "Red": baseColor (0.8, 0, 0), metallic 0, roughness 1 */
    const glint_material_desc *m = &scene->materials[0];
    assert_near(m->kd[0], 0.8f);
    assert_near(m->kd[1], 0);
    assert_near(m->ka[0], 0.8f);
    assert_near(m->ks[1], 0.04f);
    assert_near(m->ns, 1); /* 2 / 1 - 2 = 0, clamped to 1 */
    assert_int_equal(i.features, GLINT_FEATURE_BLINN | GLINT_FEATURE_SPECULAR |
                                     GLINT_FEATURE_DIFFUSE | GLINT_FEATURE_HEADLIGHT | GLINT_FEATURE_DEFAULT_CAMERA);
}

static void test_box_interleaved_equals_box(void **state)
{
    (void)state;
    load_model("Box/Box.gltf");
    glint_scene *box = scene;
    scene = NULL;
    load_model("BoxInterleaved/BoxInterleaved.gltf");
    assert_int_equal(scene->nv, box->nv);
    assert_int_equal(scene->nt, box->nt);
    const size_t n = box->nv * sizeof(float);
    assert_memory_equal(scene->px, box->px, n);
    assert_memory_equal(scene->py, box->py, n);
    assert_memory_equal(scene->pz, box->pz, n);
    assert_memory_equal(scene->nx, box->nx, n);
    assert_memory_equal(scene->ny, box->ny, n);
    assert_memory_equal(scene->nz, box->nz, n);
    assert_memory_equal(scene->idx, box->idx, box->nt * 3 * sizeof(uint32_t));
    glint_scene_destroy(box);
}

static void test_instancing(void **state)
{
    (void)state;
    load_model("SimpleMeshes/SimpleMeshes.gltf");
    glint_scene_info i = info();
    assert_int_equal(i.triangles, 2); /* one mesh, two nodes */
    assert_int_equal(i.vertices, 6);
    /* the second instance is translated by (1, 0, 0) */
    for (int v = 0; v < 3; ++v) {
        assert_near(scene->px[3 + v], scene->px[v] + 1);
        assert_near(scene->py[3 + v], scene->py[v]);
    }
}

static void test_multiple_scenes(void **state)
{
    (void)state;
    load_model("MultipleScenes/MultipleScenes.gltf");
    assert_int_equal(info().triangles, 2); /* scene 1: the square, not scene 0's triangle */
}

/* Strips and fans become triangles of the file's winding: every triangle of
 * these quads faces +Z, and together they cover it (area 1). */
static void test_strips_and_fans(void **state)
{
    (void)state;
    const char *files[] = {"04", "05", "11", "12", "06", "13", "14", "15"};
    for (size_t f = 0; f < sizeof files / sizeof files[0]; ++f) {
        char rel[128];
        snprintf(rel, sizeof rel, "Mesh_PrimitiveMode/Mesh_PrimitiveMode_%s.gltf", files[f]);
        load_model(rel);
        assert_int_equal(info().triangles, 2);
        double area = 0;
        for (uint32_t t = 0; t < 2; ++t) {
            const uint32_t *v = scene->idx + 3 * t;
            double e1[2] = {scene->px[v[1]] - scene->px[v[0]], scene->py[v[1]] - scene->py[v[0]]};
            double e2[2] = {scene->px[v[2]] - scene->px[v[0]], scene->py[v[2]] - scene->py[v[0]]};
            double z = e1[0] * e2[1] - e1[1] * e2[0];
            if (!(z > 0))
                fail_msg("%s: triangle %u winds clockwise (z = %g)", rel, t, z);
            area += z / 2;
        }
        assert_float_equal(area, 1, 1e-6);
        glint_scene_destroy(scene);
        scene = NULL;
    }
}

static void test_points_and_lines_skipped(void **state)
{
    (void)state;
    const char *files[] = {"00", "01", "02", "03", "07", "08", "09", "10"};
    for (size_t f = 0; f < sizeof files / sizeof files[0]; ++f) {
        char rel[128];
        snprintf(rel, sizeof rel, "Mesh_PrimitiveMode/Mesh_PrimitiveMode_%s.gltf", files[f]);
        test_env_clear(env);
        load_model(rel);
        assert_int_equal(info().triangles, 0);
        assert_int_equal(env->warnings, 1);
        assert_contains(env->last_warning, "skipped");
        glint_scene_destroy(scene);
        scene = NULL;
    }
}

static void test_sparse_accessor(void **state)
{
    (void)state;
    load_model("SimpleSparseAccessor/SimpleSparseAccessor.gltf");
    assert_int_equal(info().vertices, 14);
    assert_int_equal(info().triangles, 12);
    /* sparse indices 8, 10, 12 replaced by (1,2,0), (3,3,0), (5,4,0) */
    const float want[][4] = {
        {7, 0, 1, 0}, {8, 1, 2, 0}, {10, 3, 3, 0}, {12, 5, 4, 0}, {13, 6, 1, 0}};
    for (size_t k = 0; k < sizeof want / sizeof want[0]; ++k) {
        uint32_t v = (uint32_t)want[k][0];
        assert_near(scene->px[v], want[k][1]);
        assert_near(scene->py[v], want[k][2]);
        assert_near(scene->pz[v], want[k][3]);
    }
}

static void test_bad_normals(void **state)
{
    (void)state;
    load_model("BoxBadNormals/BoxBadNormals.glb");
    assert_int_equal(info().triangles, 12);
    assert_int_equal(env->warnings, 1);
    assert_contains(env->last_warning, "replaced by computed normals");
    for (uint32_t v = 0; v < scene->nv; ++v) {
        double l = sqrt((double)scene->nx[v] * scene->nx[v] + (double)scene->ny[v] * scene->ny[v] +
                        (double)scene->nz[v] * scene->nz[v]);
        assert_float_equal(l, 1, 1e-6);
    }
}

static void test_infinite_positions(void **state)
{
    (void)state;
    const char *path = model("BoxWithInfinites/BoxWithInfinites.glb");
    assert_error(glint_scene_load_file(env->ctx, path, &scene), GLINT_ERROR_INVALID_SCENE,
                 "non-finite position");
    assert_contains(env->last_error, "BoxWithInfinites.glb: mesh 0");
    assert_null(scene);
}

static void test_cameras(void **state)
{
    (void)state;
    load_model("Cameras/Cameras.gltf"); /* no "scene": scene 0 */
    const glint_scene_camera *c = &scene->camera;
    assert_true(c->present);
    assert_int_equal(c->type, GLINT_CAMERA_TYPE_PERSPECTIVE); /* the first one met */
    assert_float_equal(c->yfov, 0.7, 1e-6);
    assert_float_equal(c->znear, 0.01, 1e-6);
    assert_float_equal(c->zfar, 100, 1e-6);
    assert_float_equal(c->world[12], 0.5, 1e-6);
    assert_float_equal(c->world[13], 0.5, 1e-6);
    assert_float_equal(c->world[14], 3, 1e-6);
    assert_false(info().features & GLINT_FEATURE_DEFAULT_CAMERA);
}

static void test_point_light_glb(void **state)
{
    (void)state;
    load_model("Cubes_PointLight/Cubes.glb");
    glint_scene_info i = info();
    assert_int_equal(i.lights, 1);
    assert_int_equal(i.punctual_lights, 1);
    assert_int_equal(scene->lights[0].type, GLINT_L_POINT);
    assert_true(i.features & GLINT_FEATURE_POINT);
    assert_false(i.features & GLINT_FEATURE_HEADLIGHT);
    /* the same bytes from memory: a GLB needs no base directory */
    size_t n;
    unsigned char *d = read_all(model("Cubes_PointLight/Cubes.glb"), &n);
    glint_scene *m;
    assert_int_equal(glint_scene_load_memory(env->ctx, d, n, NULL, &m), GLINT_OK);
    glint_scene_info mi = GLINT_SCENE_INFO_INIT;
    assert_int_equal(glint_scene_get_info(m, &mi), GLINT_OK);
    assert_memory_equal(&mi, &i, sizeof mi);
    glint_scene_destroy(m);
    /* truncated GLB */
    assert_error(glint_scene_load_memory(env->ctx, d, n / 2, NULL, &m), GLINT_ERROR_PARSE,
                 "<memory>");
    assert_null(m);
    assert_error(glint_scene_load_memory(env->ctx, d, 12, NULL, &m), GLINT_ERROR_PARSE, "");
    free(d);
}

static void test_vertex_color_model(void **state)
{
    (void)state;
    load_model("VertexColorTest/VertexColorTest.gltf");
    assert_true(info().features & GLINT_FEATURE_VERTEX_COLOR);
    glint_scene_destroy(scene);
    scene = NULL;
    load_model("Box/Box.gltf");
    assert_false(info().features & GLINT_FEATURE_VERTEX_COLOR);
}

static void test_external_uri_needs_base_dir(void **state)
{
    (void)state;
    const char *path = model("Box/Box.gltf");
    size_t n;
    unsigned char *d = read_all(path, &n);
    assert_error(glint_scene_load_memory(env->ctx, d, n, NULL, &scene), GLINT_ERROR_IO, "Box0.bin");
    assert_contains(env->last_error, "base directory");
    assert_null(scene);
    char dir[8192];
    snprintf(dir, sizeof dir, "%s/Box", models_dir());
    assert_int_equal(glint_scene_load_memory(env->ctx, d, n, dir, &scene), GLINT_OK);
    assert_int_equal(info().triangles, 12);
    glint_scene_destroy(scene);
    scene = NULL;
    /* a base directory without the file */
    assert_error(glint_scene_load_memory(env->ctx, d, n, "/nonexistent-dir", &scene),
                 GLINT_ERROR_IO, "Box0.bin");
    free(d);
}

/* Writes a one-triangle glTF whose buffer has URI uri into dir/name. */
static void write_uri_scene(const char *dir, const char *name, const char *uri)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f,
            "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
            "\"nodes\":[{\"mesh\":0}],\"meshes\":[{\"primitives\":[{\"attributes\":"
            "{\"POSITION\":0}}]}],\"buffers\":[{\"uri\":\"%s\",\"byteLength\":36}],"
            "\"bufferViews\":[{\"buffer\":0,\"byteLength\":36}],\"accessors\":[{"
            "\"bufferView\":0,\"componentType\":5126,\"count\":3,\"type\":\"VEC3\","
            "\"min\":[0,0,0],\"max\":[1,1,0]}]}",
            uri);
    fclose(f);
}

static void write_triangle_bin(const char *path)
{
    const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(pos, sizeof pos, 1, f), 1);
    fclose(f);
}

/* Buffer URIs stay in the scene file's directory tree by default: a file
 * beside it or below it loads; "..", an absolute path, a file: URI and a
 * symbolic link out of the tree are GLINT_ERROR_ACCESS, naming the URI and
 * the option (and nothing is read: the target holds a valid buffer); with
 * glint_context_desc.allow_outside_uris they load. */
static void test_uri_confinement(void **state)
{
    (void)state;
    char root[] = "/tmp/glint-uri-XXXXXX";
    assert_non_null(mkdtemp(root));
    char dir[256], sub[256], path[1024], uri[1024];
    snprintf(dir, sizeof dir, "%s/scene", root);
    snprintf(sub, sizeof sub, "%s/scene/data", root);
    assert_int_equal(mkdir(dir, 0700), 0);
    assert_int_equal(mkdir(sub, 0700), 0);
    snprintf(path, sizeof path, "%s/outside.bin", root);
    write_triangle_bin(path);
    snprintf(path, sizeof path, "%s/inside.bin", sub);
    write_triangle_bin(path);
    snprintf(path, sizeof path, "%s/link.bin", dir);
    char target[512];
    snprintf(target, sizeof target, "%s/outside.bin", root);
    assert_int_equal(symlink(target, path), 0);
    write_uri_scene(dir, "below.gltf", "data/inside.bin");
    write_uri_scene(dir, "below_dots.gltf", "data/../data/inside.bin");
    write_uri_scene(dir, "up.gltf", "../outside.bin");
    snprintf(uri, sizeof uri, "%s/outside.bin", root);
    write_uri_scene(dir, "absolute.gltf", uri);
    snprintf(uri, sizeof uri, "file://%s/outside.bin", root);
    write_uri_scene(dir, "file.gltf", uri);
    write_uri_scene(dir, "link.gltf", "link.bin");
    const char *ok[] = {"below.gltf", "below_dots.gltf"};
    for (int i = 0; i < 2; ++i) {
        snprintf(path, sizeof path, "%s/%s", dir, ok[i]);
        assert_int_equal(glint_scene_load_file(env->ctx, path, &scene), GLINT_OK);
        assert_int_equal(info().triangles, 1);
        glint_scene_destroy(scene);
        scene = NULL;
    }
    const struct {
        const char *name, *why;
    } refused[] = {{"up.gltf", "outside"},
                   {"absolute.gltf", "absolute path"},
                   {"file.gltf", "file: URI"},
                   {"link.gltf", "outside"}};
    for (int i = 0; i < 4; ++i) {
        snprintf(path, sizeof path, "%s/%s", dir, refused[i].name);
        assert_error(glint_scene_load_file(env->ctx, path, &scene), GLINT_ERROR_ACCESS,
                     refused[i].why);
        assert_contains(env->last_error, "allow_outside_uris");
        assert_null(scene);
    }
    /* the same from memory with the directory as the base */
    size_t n;
    snprintf(path, sizeof path, "%s/up.gltf", dir);
    unsigned char *d = read_all(path, &n);
    assert_error(glint_scene_load_memory(env->ctx, d, n, dir, &scene), GLINT_ERROR_ACCESS,
                 "../outside.bin");
    /* and without a base: nothing is read at all */
    assert_error(glint_scene_load_memory(env->ctx, d, n, NULL, &scene), GLINT_ERROR_IO,
                 "base directory");
    /* allowed: "..", the absolute path, the file: URI and the link load */
    glint_context_desc cd = GLINT_CONTEXT_DESC_INIT;
    cd.allow_outside_uris = 1;
    glint_context *open_ctx = NULL;
    assert_int_equal(glint_context_create(&cd, &open_ctx), GLINT_OK);
    const char *allowed[] = {"up.gltf", "absolute.gltf", "file.gltf", "link.gltf"};
    for (int i = 0; i < 4; ++i) {
        snprintf(path, sizeof path, "%s/%s", dir, allowed[i]);
        glint_scene *s2 = NULL;
        assert_int_equal(glint_scene_load_file(open_ctx, path, &s2), GLINT_OK);
        glint_scene_destroy(s2);
    }
    assert_int_equal(glint_scene_load_memory(open_ctx, d, n, dir, &scene), GLINT_OK);
    glint_scene_destroy(scene);
    scene = NULL;
    glint_context_destroy(open_ctx);
    free(d);
    const char *files[] = {"scene/below.gltf", "scene/below_dots.gltf", "scene/up.gltf",
                           "scene/absolute.gltf", "scene/file.gltf", "scene/link.gltf",
                           "scene/link.bin", "scene/data/inside.bin", "outside.bin"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; ++i) {
        snprintf(path, sizeof path, "%s/%s", root, files[i]);
        unlink(path);
    }
    rmdir(sub), rmdir(dir), rmdir(root);
}

static void test_file_errors(void **state)
{
    (void)state;
    assert_error(glint_scene_load_file(env->ctx, "/nonexistent/scene.gltf", &scene), GLINT_ERROR_IO,
                 "/nonexistent/scene.gltf");
    assert_null(scene);
    assert_error(glint_scene_load_file(env->ctx, "/", &scene), GLINT_ERROR_IO, "/");
    assert_int_equal(glint_scene_load_file(env->ctx, NULL, &scene), GLINT_ERROR_INVALID_ARGUMENT);
    assert_int_equal(glint_scene_load_file(env->ctx, "x.gltf", NULL), GLINT_ERROR_INVALID_ARGUMENT);
    assert_int_equal(glint_scene_load_memory(env->ctx, NULL, 3, NULL, &scene),
                     GLINT_ERROR_INVALID_ARGUMENT);
    assert_error(glint_scene_load_memory(env->ctx, "", 0, NULL, &scene), GLINT_ERROR_PARSE,
                 "empty");
}

/* ------------------------------------------------------------ glTF built in memory */

/* One triangle: positions (36 bytes) then u16 indices (6 bytes, 2 padding). */
typedef struct tri_buffer {
    float pos[9];
    uint16_t idx[4];
} tri_buffer;

static const tri_buffer good_tri = {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2, 0}};

/* A one-triangle file; the %s parts are spliced in: extra top-level members,
 * then the POSITION accessor's bufferView/count, then the indices accessor. */
#define TRI_JSON(top, pos_acc, idx_acc)                                                         \
    "{\"asset\": {\"version\": \"2.0\"}, " top "\"scene\": 0, \"scenes\": [{\"nodes\": [0]}], " \
    "\"nodes\": [{\"mesh\": 0}], "                                                              \
    "\"meshes\": [{\"primitives\": [{\"attributes\": {\"POSITION\": 0}, \"indices\": 1}]}], "   \
    "\"buffers\": [{\"byteLength\": @LEN@, \"uri\": \"@URI@\"}], "                              \
    "\"bufferViews\": [{\"buffer\": 0, \"byteLength\": 36}, "                                   \
    "{\"buffer\": 0, \"byteOffset\": 36, \"byteLength\": 6}], "                                 \
    "\"accessors\": [{\"componentType\": 5126, \"type\": \"VEC3\", " pos_acc "}, "              \
    "{\"componentType\": 5123, \"type\": \"SCALAR\", " idx_acc "}]}"
#define POS_OK "\"bufferView\": 0, \"count\": 3"
#define IDX_OK "\"bufferView\": 1, \"count\": 3"

static glint_result load_json(const char *json, const tri_buffer *buf)
{
    char *text = test_with_buffer(json, buf, sizeof *buf);
    glint_scene_destroy(scene);
    scene = NULL;
    glint_result r = glint_scene_load_memory(env->ctx, text, strlen(text), NULL, &scene);
    free(text);
    return r;
}

static void test_memory_triangle(void **state)
{
    (void)state;
    assert_int_equal(load_json(TRI_JSON("", POS_OK, IDX_OK), &good_tri), GLINT_OK);
    assert_int_equal(info().triangles, 1);
    assert_int_equal(env->errors, 0);
    assert_int_equal(env->warnings, 0);
    /* computed normals: the face faces +Z */
    assert_near(scene->nz[0], 1);
}

static void test_malformed_memory(void **state)
{
    (void)state;
    tri_buffer b = good_tri;
    assert_error(load_json("{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [", &b),
                 GLINT_ERROR_PARSE, "<memory>");
    assert_error(load_json("not json at all", &b), GLINT_ERROR_PARSE, "<memory>");
    assert_error(load_json("{\"scenes\": []}", &b), GLINT_ERROR_PARSE, "asset");
    /* nesting deep enough to overflow a recursive converter */
    size_t depth = 100000;
    char *deep = malloc(2 * depth + 64);
    assert_non_null(deep);
    strcpy(deep, "{\"asset\": {\"version\": \"2.0\"}, \"extras\": ");
    size_t at = strlen(deep);
    memset(deep + at, '[', depth);
    memset(deep + at + depth, ']', depth);
    strcpy(deep + at + 2 * depth, "}");
    assert_error(glint_scene_load_memory(env->ctx, deep, strlen(deep), NULL, &scene),
                 GLINT_ERROR_PARSE, "nested");
    free(deep);

    /* an index beyond the vertices */
    b.idx[2] = 5;
    assert_error(load_json(TRI_JSON("", POS_OK, IDX_OK), &b), GLINT_ERROR_INVALID_SCENE,
                 "out of range");
    assert_null(scene);
    b = good_tri;
    /* a NaN position */
    b.pos[4] = NAN;
    assert_error(load_json(TRI_JSON("", POS_OK, IDX_OK), &b), GLINT_ERROR_INVALID_SCENE,
                 "vertex 1 has a non-finite position");
    b = good_tri;
    /* a bufferView that does not exist */
    assert_error(load_json(TRI_JSON("", "\"bufferView\": 7, \"count\": 3", IDX_OK), &b),
                 GLINT_ERROR_INVALID_SCENE, "bufferView 7 out of range");
    /* an accessor overrunning its bufferView */
    assert_error(load_json(TRI_JSON("", "\"bufferView\": 0, \"count\": 4", IDX_OK), &b),
                 GLINT_ERROR_INVALID_SCENE, "overrun");
    assert_error(
        load_json(TRI_JSON("", "\"bufferView\": 0, \"byteOffset\": 4, \"count\": 3", IDX_OK), &b),
        GLINT_ERROR_INVALID_SCENE, "overrun");
    /* a POSITION accessor of the wrong type */
    assert_error(
        load_json(TRI_JSON("", "\"bufferView\": 0, \"count\": 3, \"type\": \"VEC2\"", IDX_OK), &b),
        GLINT_ERROR_INVALID_SCENE, "POSITION");
    /* tinygltf's own structural checks: an indices accessor without a bufferView */
    assert_error(load_json(TRI_JSON("", POS_OK, "\"bufferView\": 9, \"count\": 3"), &b),
                 GLINT_ERROR_PARSE, "bufferView");
    /* a buffer shorter than its bufferView */
    static const char short_buffer[] =
        "{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [0]}], "
        "\"nodes\": [{\"mesh\": 0}], "
        "\"meshes\": [{\"primitives\": [{\"attributes\": {\"POSITION\": 0}}]}], "
        "\"buffers\": [{\"byteLength\": @LEN@, \"uri\": \"@URI@\"}], "
        "\"bufferViews\": [{\"buffer\": 0, \"byteLength\": 400}], "
        "\"accessors\": [{\"bufferView\": 0, \"componentType\": 5126, \"type\": \"VEC3\", "
        "\"count\": 3}]}";
    assert_error(load_json(short_buffer, &b), GLINT_ERROR_INVALID_SCENE, "does not fit in buffer");
    /* a data: URI whose length is not byteLength (tinygltf's check) */
    static const char wrong_length[] = "{\"asset\": {\"version\": \"2.0\"}, \"buffers\": "
                                       "[{\"byteLength\": 3, \"uri\": \"@URI@\"}]}";
    assert_error(load_json(wrong_length, &b), GLINT_ERROR_PARSE, "uri");
    assert_int_equal(env->warnings, 0);
}

static void test_extensions_required(void **state)
{
    (void)state;
    assert_error(load_json(TRI_JSON("\"extensionsRequired\": [\"KHR_draco_mesh_compression\"], ",
                                    POS_OK, IDX_OK),
                           &good_tri),
                 GLINT_ERROR_UNSUPPORTED, "KHR_draco_mesh_compression");
    assert_error(load_json(TRI_JSON("\"extensionsRequired\": [\"EXT_meshopt_compression\"], ",
                                    POS_OK, IDX_OK),
                           &good_tri),
                 GLINT_ERROR_UNSUPPORTED, "EXT_meshopt_compression");
    assert_error(
        load_json(TRI_JSON("\"extensionsRequired\": [\"VENDOR_unknown\"], ", POS_OK, IDX_OK),
                  &good_tri),
        GLINT_ERROR_UNSUPPORTED, "VENDOR_unknown");
    /* extensions that only change materials or textures: accepted, one warning */
    assert_int_equal(load_json(TRI_JSON("\"extensionsRequired\": [\"KHR_materials_unlit\", "
                                        "\"KHR_texture_transform\", \"KHR_lights_punctual\"], ",
                                        POS_OK, IDX_OK),
                               &good_tri),
                     GLINT_OK);
    assert_int_equal(env->warnings, 1);
    assert_contains(env->last_warning, "KHR_materials_unlit, KHR_texture_transform");
}

static void test_malformed_structure(void **state)
{
    (void)state;
    static const char *cases[][2] = {
        {"{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [{}]}", "no scene"},
        {"{\"asset\": {\"version\": \"2.0\"}, \"scene\": 2, \"scenes\": [{}]}", "default scene 2"},
        {"{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [0]}], "
         "\"nodes\": [{\"children\": [1]}, {\"children\": [0]}]}",
         "cycle"},
        {"{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [0]}], "
         "\"nodes\": [{}, {\"children\": [2]}, {\"children\": [1]}]}",
         "cycle"},
        {"{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [0]}], "
         "\"nodes\": [{\"children\": [1]}, {}, {\"children\": [1]}]}",
         "two nodes"},
        {"{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [3]}], \"nodes\": [{}]}",
         "scene node 3"},
        {"{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [0]}], "
         "\"nodes\": [{\"mesh\": 4}]}",
         "mesh 4 out of range"},
        {"{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [0]}], "
         "\"nodes\": [{\"camera\": 1}]}",
         "camera 1 out of range"},
        {"{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [0]}], "
         "\"nodes\": [{\"extensions\": {\"KHR_lights_punctual\": {\"light\": 0}}}]}",
         "light 0 out of range"},
        {"{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [0]}], "
         "\"nodes\": [{\"matrix\": [1, 0, 0]}]}",
         "matrix"},
        {"{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [0]}], "
         "\"nodes\": [{\"extras\": {\"area_light\": {\"samples\": [2, -1]}}}]}",
         "area_light"},
        {"{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"extras\": {\"ambient\": 1}}]}",
         "ambient"},
        {"{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [0]}], "
         "\"nodes\": [{\"extensions\": {\"KHR_lights_punctual\": {\"light\": 0}}}], "
         "\"extensions\": {\"KHR_lights_punctual\": {\"lights\": [{\"type\": \"point\", "
         "\"intensity\": -1}]}}}",
         "intensity = -1"},
        {"{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [0]}], "
         "\"nodes\": [{\"extensions\": {\"KHR_lights_punctual\": {\"light\": 0}}}], "
         "\"extensions\": {\"KHR_lights_punctual\": {\"lights\": [{\"type\": \"point\", "
         "\"extras\": {\"attenuation\": [1, 2]}}]}}}",
         "attenuation"},
        {"{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [0]}], "
         "\"nodes\": [{\"extensions\": {\"KHR_lights_punctual\": {\"light\": 0}}}], "
         "\"extensions\": {\"KHR_lights_punctual\": {\"lights\": [{\"type\": \"point\", "
         "\"extras\": {\"shadows\": 1}}]}}}",
         "extras.shadows must be true or false"},
        {"{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"extras\": {\"shadows\": \"yes\"}}]}",
         "scene.extras.shadows must be true or false"},
        {"{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [0]}], "
         "\"nodes\": [{\"extras\": {\"area_light\": {\"shadows\": 2}}}]}",
         "area_light"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        test_env_clear(env);
        glint_result r =
            glint_scene_load_memory(env->ctx, cases[i][0], strlen(cases[i][0]), NULL, &scene);
        if (r != GLINT_ERROR_INVALID_SCENE || env->errors != 1 ||
            !strstr(env->last_error, cases[i][1]))
            fail_msg("case %zu: %s (%d errors): \"%s\", expected INVALID_SCENE with \"%s\"", i,
                     glint_result_name(r), env->errors, env->last_error, cases[i][1]);
        assert_null(scene);
    }
    /* a malformed extras.phong names the key and the material */
    static const char bad_phong[] =
        "{\"asset\": {\"version\": \"2.0\"}, \"scenes\": [{\"nodes\": [0]}], "
        "\"nodes\": [{\"mesh\": 0}], "
        "\"meshes\": [{\"primitives\": [{\"attributes\": {\"POSITION\": 0}, \"material\": 0}]}], "
        "\"materials\": [{\"name\": \"odd\", \"extras\": {\"phong\": {\"kd\": \"red\"}}}], "
        "\"buffers\": [{\"byteLength\": @LEN@, \"uri\": \"@URI@\"}], "
        "\"bufferViews\": [{\"buffer\": 0, \"byteLength\": 36}], "
        "\"accessors\": [{\"bufferView\": 0, \"componentType\": 5126, \"type\": \"VEC3\", "
        "\"count\": 3}]}";
    test_env_clear(env);
    assert_error(load_json(bad_phong, &good_tri), GLINT_ERROR_INVALID_SCENE, "phong.kd");
    assert_contains(env->last_error, "'odd'");
}

/* ------------------------------------------------------------ the conventions' extras */

/* positions (36 bytes), COLOR_0 as normalized u8 RGBA (12 bytes), COLOR_0 as
 * normalized u16 RGB (18 bytes + 2 padding) */
typedef struct conv_buffer {
    float pos[9];
    uint8_t c8[12];
    uint16_t c16[10];
} conv_buffer;

static const char conventions_json[] =
    "{\"asset\": {\"version\": \"2.0\"}, \"scene\": 0,"
    " \"extensionsUsed\": [\"KHR_lights_punctual\"],"
    " \"scenes\": [{\"nodes\": [0, 2, 3, 4, 5, 6, 7, 8, 9],"
    "   \"extras\": {\"ambient\": [0.1, 0.2, 0.3], \"infinite_viewer\": true,"
    "                \"specular\": \"phong\"}}],"
    " \"nodes\": ["
    "  {\"name\": \"parent\", \"matrix\": [1,0,0,0, 0,1,0,0, 0,0,1,0, 10,0,0,1],"
    "   \"children\": [1]},"
    "  {\"name\": \"child\", \"scale\": [2, 2, 2], \"mesh\": 0},"
    "  {\"translation\": [1, 2, 3], \"extensions\": {\"KHR_lights_punctual\": {\"light\": 0}}},"
    "  {\"translation\": [0, 4, 0], \"rotation\": [-0.70710678, 0, 0, 0.70710678],"
    "   \"extensions\": {\"KHR_lights_punctual\": {\"light\": 1}}},"
    "  {\"extensions\": {\"KHR_lights_punctual\": {\"light\": 2}}},"
    "  {\"rotation\": [0.70710678, 0, 0, 0.70710678],"
    "   \"extensions\": {\"KHR_lights_punctual\": {\"light\": 3}}},"
    "  {\"extensions\": {\"KHR_lights_punctual\": {\"light\": 4}}},"
    "  {\"translation\": [0, 5, 0], \"rotation\": [-0.70710678, 0, 0, 0.70710678],"
    "   \"extras\": {\"area_light\": {\"size\": [2, 1], \"samples\": [2, 2],"
    "                \"color\": [1, 0.5, 0.25], \"intensity\": 8}}},"
    "  {\"translation\": [0, 0, 10], \"camera\": 0},"
    "  {\"camera\": 1}],"
    " \"cameras\": ["
    "  {\"type\": \"orthographic\","
    "   \"orthographic\": {\"xmag\": 3, \"ymag\": 2, \"znear\": 0.5, \"zfar\": 50}},"
    "  {\"type\": \"perspective\", \"perspective\": {\"yfov\": 1, \"znear\": 0.1}}],"
    " \"extensions\": {\"KHR_lights_punctual\": {\"lights\": ["
    "  {\"type\": \"point\", \"color\": [1, 0.5, 0.25], \"intensity\": 2,"
    "   \"extras\": {\"attenuation\": [1, 0.5, 0.25]}},"
    "  {\"type\": \"spot\", \"range\": 10,"
    "   \"spot\": {\"innerConeAngle\": 0.1, \"outerConeAngle\": 0.6},"
    "   \"extras\": {\"warn_exponent\": 8}},"
    "  {\"type\": \"spot\", \"spot\": {\"outerConeAngle\": 0.5, \"extras\": {\"warn_exponent\": "
    "4}}},"
    "  {\"type\": \"directional\", \"intensity\": 3, \"extras\": {\"shadows\": true}},"
    "  {\"type\": \"spot\", \"spot\": {\"innerConeAngle\": 0.2, \"outerConeAngle\": 0.4}}]}},"
    " \"materials\": ["
    "  {\"name\": \"phong\", \"doubleSided\": true, \"extras\": {\"phong\": {"
    "   \"kd\": [0.2, 0.4, 0.6], \"ks\": [0.5, 0.5, 0.5], \"ns\": 64, \"fresnel\": true}}},"
    "  {\"name\": \"pbr\", \"alphaMode\": \"BLEND\", \"pbrMetallicRoughness\": {"
    "   \"baseColorFactor\": [0.5, 0.5, 0.5, 0.5], \"metallicFactor\": 0.25,"
    "   \"roughnessFactor\": 0.5}},"
    "  {\"name\": \"partial\", \"extras\": {\"phong\": {\"ka\": [0.1, 0.1, 0.1], \"kt\": 0.25}}}],"
    " \"meshes\": [{\"name\": \"m\", \"primitives\": ["
    "  {\"attributes\": {\"POSITION\": 0, \"COLOR_0\": 1}, \"material\": 0},"
    "  {\"attributes\": {\"POSITION\": 0, \"COLOR_0\": 2}, \"material\": 1},"
    "  {\"attributes\": {\"POSITION\": 0}, \"material\": 2},"
    "  {\"attributes\": {\"POSITION\": 0}}]}],"
    " \"buffers\": [{\"byteLength\": @LEN@, \"uri\": \"@URI@\"}],"
    " \"bufferViews\": [{\"buffer\": 0, \"byteLength\": 36},"
    "  {\"buffer\": 0, \"byteOffset\": 36, \"byteLength\": 12},"
    "  {\"buffer\": 0, \"byteOffset\": 48, \"byteLength\": 18}],"
    " \"accessors\": ["
    "  {\"bufferView\": 0, \"componentType\": 5126, \"count\": 3, \"type\": \"VEC3\"},"
    "  {\"bufferView\": 1, \"componentType\": 5121, \"normalized\": true, \"count\": 3,"
    "   \"type\": \"VEC4\"},"
    "  {\"bufferView\": 2, \"componentType\": 5123, \"normalized\": true, \"count\": 3,"
    "   \"type\": \"VEC3\"}]}";

static void test_conventions_extras(void **state)
{
    (void)state;
    conv_buffer b = {{0, 0, 0, 1, 0, 0, 0, 1, 0},
                     {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 128, 7},
                     {65535, 32768, 0, 0, 65535, 0, 0, 0, 65535, 0}};
    char *text = test_with_buffer(conventions_json, &b, sizeof b);
    glint_result r = glint_scene_load_memory(env->ctx, text, strlen(text), NULL, &scene);
    free(text);
    if (r != GLINT_OK)
        fail_msg("%s: %s", glint_result_name(r), env->last_error);
    glint_scene_info i = info();
    assert_int_equal(i.vertices, 12);
    assert_int_equal(i.triangles, 4);
    assert_int_equal(i.materials, 4);
    assert_int_equal(i.transmissive_materials, 2);
    assert_int_equal(env->warnings, 0); /* transmissive surfaces are composited: no warning */

    /* hierarchy: translate (10,0,0) * scale 2 */
    assert_near(scene->px[1], 12);
    assert_near(scene->py[2], 2);
    assert_near(scene->px[2], 10);

    /* materials, in the order of first use */
    const glint_material_desc *m = scene->materials;
    assert_near(m[0].kd[1], 0.4f);
    assert_near(m[0].ka[2], 0.6f); /* kd without ka sets ka */
    assert_near(m[0].ks[0], 0.5f);
    assert_near(m[0].ns, 64);
    assert_int_equal(m[0].fresnel, 1);
    assert_int_equal(m[0].double_sided, 1);
    assert_near(m[1].kd[0], 0.375f); /* 0.5 * (1 - 0.25) */
    assert_near(m[1].ka[0], 0.375f);
    assert_near(m[1].ks[0], 0.155f); /* 0.04 * 0.75 + 0.5 * 0.25 */
    assert_near(m[1].ns, 30);        /* alpha = 0.25: 2 / 0.0625 - 2 */
    assert_near(m[1].kt, 0.5f);      /* BLEND: 1 - alpha */
    assert_int_equal(m[1].double_sided, 0);
    assert_near(m[2].ka[0], 0.1f); /* phong ka wins, the rest from PBR defaults */
    assert_near(m[2].kd[0], 0);    /* metallic 1 */
    assert_near(m[2].ks[0], 1);
    assert_near(m[2].ns, 1);
    assert_near(m[2].kt, 0.25f);
    assert_near(m[3].kd[0], 0.8f); /* no material */
    assert_near(m[3].ka[0], 0.8f);
    assert_near(m[3].ks[0], 0.04f);
    assert_near(m[3].ns, 32);

    /* COLOR_0 multiplies kd: u8 RGBA (alpha ignored), then u16 RGB */
    assert_near(scene->kdr[0], 0.2f);
    assert_near(scene->kdg[0], 0);
    assert_near(scene->kdg[1], 0.4f);
    assert_near(scene->kdb[2], 0.6f * 128 / 255);
    assert_near(scene->kdr[3], 0.375f);
    assert_near(scene->kdg[3], 0.375f * 32768 / 65535);
    assert_near(scene->kdb[5], 0.375f);
    assert_near(scene->kdr[11], 0.8f);

    /* lights in depth-first order, then the area light's 4 samples */
    assert_int_equal(i.lights, 9);
    assert_int_equal(i.punctual_lights, 5);
    assert_int_equal(i.area_lights, 1);
    const glint_gpu_light *L = scene->lights;
    assert_int_equal(L[0].type, GLINT_L_POINT);
    assert_int_equal(L[0].att, GLINT_A_EMPIRICAL);
    assert_near(L[0].a[0], 1);
    assert_near(L[0].a[1], 0.5f);
    assert_near(L[0].a[2], 0.25f);
    assert_near(L[0].color[0], 2);
    assert_near(L[0].color[2], 0.5f);
    assert_near(L[0].p[0], 1);
    assert_near(L[0].p[2], 3);
    assert_int_equal(L[1].type, GLINT_L_SPOT_WARN);
    assert_int_equal(L[1].att, GLINT_A_RANGE);
    assert_near(L[1].inv_range2, 0.01f);
    assert_near(L[1].warn_p, 8);
    assert_near(L[1].cos_outer, cosf(0.6f));
    assert_near(L[1].p[1], 4);
    assert_near(L[1].axis[1], -1); /* rotated -90 about X: -Z -> -Y */
    assert_near(L[1].color[0], 1); /* no colour: white, intensity 1 */
    assert_int_equal(L[2].type, GLINT_L_SPOT_WARN);
    assert_near(L[2].warn_p, 4); /* from spot.extras */
    assert_int_equal(L[2].att, GLINT_A_INVSQ);
    assert_int_equal(L[3].type, GLINT_L_DIRECTIONAL);
    assert_int_equal(L[3].casts, 1); /* extras.shadows */
    assert_int_equal(L[0].casts, 0);
    assert_true(i.features & GLINT_FEATURE_SHADOWS);
    assert_int_equal(L[3].att, GLINT_A_NONE);
    assert_near(L[3].axis[1], 1); /* rotated +90 about X: -Z -> +Y */
    assert_near(L[3].p[1], -1);
    assert_near(L[3].color[1], 3);
    assert_int_equal(L[4].type, GLINT_L_SPOT_SMOOTH);
    assert_near(L[4].cos_outer, cosf(0.4f));
    assert_float_equal(L[4].spot_scale, 1 / (cosf(0.2f) - cosf(0.4f)), 1e-2);
    const float sx[4] = {-0.5f, 0.5f, -0.5f, 0.5f}, sy[4] = {-0.25f, -0.25f, 0.25f, 0.25f};
    for (int k = 0; k < 4; ++k) {
        const glint_gpu_light *g = &L[5 + k];
        assert_int_equal(g->type, GLINT_L_SPOT_WARN);
        assert_near(g->warn_p, 1);
        assert_near(g->p[0], sx[k]);
        assert_near(g->p[1], 5);
        assert_near(g->p[2], -sy[k]); /* local Y -> world -Z */
        assert_near(g->axis[1], -1);
        assert_near(g->color[0], 2); /* 8 / 4 */
        assert_near(g->color[1], 1);
        assert_near(g->color[2], 0.5f);
    }

    /* settings and the first camera */
    assert_near(scene->settings.ambient[2], 0.3f);
    assert_int_equal(scene->settings.specular, GLINT_SPECULAR_MODEL_PHONG);
    assert_int_equal(scene->settings.infinite_viewer, 1);
    assert_true(scene->camera.present);
    assert_int_equal(scene->camera.type, GLINT_CAMERA_TYPE_ORTHOGRAPHIC);
    assert_float_equal(scene->camera.ymag, 2, 1e-6);
    assert_float_equal(scene->camera.znear, 0.5, 1e-6);
    assert_float_equal(scene->camera.zfar, 50, 1e-6);
    assert_float_equal(scene->camera.world[14], 10, 1e-6);

    uint32_t want = GLINT_FEATURE_POINT | GLINT_FEATURE_DIRECTIONAL | GLINT_FEATURE_SPOT_SMOOTH |
                    GLINT_FEATURE_SPOT_WARN | GLINT_FEATURE_AREA | GLINT_FEATURE_ATT_INVSQ |
                    GLINT_FEATURE_ATT_RANGE | GLINT_FEATURE_ATT_EMPIRICAL | GLINT_FEATURE_PHONG |
                    GLINT_FEATURE_FRESNEL | GLINT_FEATURE_SPECULAR | GLINT_FEATURE_INFINITE_VIEWER |
                    GLINT_FEATURE_AMBIENT | GLINT_FEATURE_TWO_SIDED | GLINT_FEATURE_VERTEX_COLOR |
                    GLINT_FEATURE_TRANSMISSION | GLINT_FEATURE_ORTHOGRAPHIC | GLINT_FEATURE_DIFFUSE |
                    GLINT_FEATURE_SHADOWS;
    assert_int_equal(i.features, want);
}

/* kt and alphaMode (scene conventions, "Material"): KHR_materials_transmission's
 * factor wins over BLEND's 1 - alpha; MASK below its cutoff is not drawn,
 * at or above it is opaque. */
static void test_transmission_and_mask(void **state)
{
    (void)state;
#define PRIM(m) "{\"attributes\": {\"POSITION\": 0}, \"indices\": 1, \"material\": " #m "}"
    static const char json[] =
        "{\"asset\": {\"version\": \"2.0\"}, \"scene\": 0, \"scenes\": [{\"nodes\": [0]}], "
        "\"nodes\": [{\"mesh\": 0}], \"meshes\": [{\"primitives\": [" PRIM(0) ", " PRIM(1) ", "
        PRIM(2) ", " PRIM(3) ", " PRIM(4) "]}], "
        "\"extensionsUsed\": [\"KHR_materials_transmission\"], \"materials\": ["
        "{\"alphaMode\": \"BLEND\", \"pbrMetallicRoughness\": {\"baseColorFactor\": [1, 1, 1, 0.5],"
        " \"roughnessFactor\": 0.25}, \"extensions\": {\"KHR_materials_transmission\": "
        "{\"transmissionFactor\": 0.7}, \"KHR_materials_ior\": {\"ior\": 1.33}, "
        "\"KHR_materials_volume\": {\"thicknessFactor\": 0.2}}, "
        "\"extras\": {\"phong\": {\"thickness\": 0.4}}}, "
        "{\"alphaMode\": \"BLEND\", \"pbrMetallicRoughness\": {\"baseColorFactor\": [1, 1, 1, 0.25]}}, "
        "{\"alphaMode\": \"MASK\", \"pbrMetallicRoughness\": {\"baseColorFactor\": [1, 1, 1, 0.3]}}, "
        "{\"alphaMode\": \"MASK\", \"alphaCutoff\": 0.9, "
        "\"pbrMetallicRoughness\": {\"baseColorFactor\": [1, 1, 1, 0.8]}}, "
        "{\"alphaMode\": \"MASK\", \"pbrMetallicRoughness\": {\"baseColorFactor\": [1, 1, 1, 0.6]}}], "
        "\"buffers\": [{\"byteLength\": @LEN@, \"uri\": \"@URI@\"}], "
        "\"bufferViews\": [{\"buffer\": 0, \"byteLength\": 36}, "
        "{\"buffer\": 0, \"byteOffset\": 36, \"byteLength\": 6}], "
        "\"accessors\": [{\"componentType\": 5126, \"type\": \"VEC3\", " POS_OK "}, "
        "{\"componentType\": 5123, \"type\": \"SCALAR\", " IDX_OK "}]}";
#undef PRIM
    test_env_clear(env);
    assert_int_equal(load_json(json, &good_tri), GLINT_OK);
    glint_scene_info i = info();
    assert_int_equal(i.triangles, 3); /* the two MASK primitives below their cutoffs are not drawn */
    assert_int_equal(i.transmissive_materials, 2);
    assert_int_equal(env->warnings, 1);
    assert_contains(env->last_warning, "2 primitive(s) of alphaMode MASK below their alphaCutoff");
    float kt[3];
    for (uint32_t t = 0; t < 3; ++t)
        kt[t] = scene->materials[scene->mat[scene->idx[3 * t]]].kt;
    assert_float_equal(kt[0], 0.7f, 0);  /* the extension wins over BLEND */
    assert_float_equal(kt[1], 0.75f, 0); /* BLEND: 1 - alpha */
    assert_float_equal(kt[2], 0.0f, 0);  /* MASK at or above the cutoff: opaque */
    assert_int_equal(scene->transmissive_tris, 2);
    /* the glass parameters: ior from KHR_materials_ior, thickness from
     * extras.phong over KHR_materials_volume, frost the roughness; the
     * others their defaults */
    const glint_material_desc *m0 = &scene->materials[scene->mat[scene->idx[0]]];
    assert_float_equal(m0->ior, 1.33f, 0);
    assert_float_equal(m0->thickness, 0.4f, 0);
    assert_float_equal(m0->frost, 0.25f, 0);
    const glint_material_desc *m1 = &scene->materials[scene->mat[scene->idx[3]]];
    assert_float_equal(m1->ior, 1.5f, 0);
    assert_float_equal(m1->thickness, 0, 0);
    assert_float_equal(m1->frost, 0, 0);
}

int main(int argc, char **argv)
{
#define T(f) cmocka_unit_test_setup_teardown(f, setup, teardown)
    const struct CMUnitTest tests[] = {
        T(test_all_models),
        T(test_box),
        T(test_box_interleaved_equals_box),
        T(test_instancing),
        T(test_multiple_scenes),
        T(test_strips_and_fans),
        T(test_points_and_lines_skipped),
        T(test_sparse_accessor),
        T(test_bad_normals),
        T(test_infinite_positions),
        T(test_cameras),
        T(test_point_light_glb),
        T(test_vertex_color_model),
        T(test_external_uri_needs_base_dir),
        T(test_uri_confinement),
        T(test_file_errors),
        T(test_memory_triangle),
        T(test_malformed_memory),
        T(test_extensions_required),
        T(test_malformed_structure),
        T(test_conventions_extras),
        T(test_transmission_and_mask),
    };
#undef T
    return test_main(argc, argv, "gltf", tests, test_env_setup, test_env_teardown);
}
