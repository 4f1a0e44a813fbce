/* util.c: see util.h. */
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "util.h"

static void capture(void *user, glint_log_level level, glint_result code, const char *msg)
{
    test_env *e = user;
    if (level == GLINT_LOG_LEVEL_ERROR) {
        e->errors++;
        e->last_code = code;
        snprintf(e->last_error, sizeof e->last_error, "%s", msg);
    } else if (level == GLINT_LOG_LEVEL_WARNING) {
        e->warnings++;
        snprintf(e->last_warning, sizeof e->last_warning, "%s", msg);
    }
    if (getenv("GLINT_TEST_VERBOSE"))
        fprintf(stderr, "  log[%d] %s: %s\n", level, glint_result_name(code), msg);
}

int test_env_setup(void **state)
{
    return test_env_setup_with(state, NULL);
}

int test_env_setup_with(void **state, const glint_allocator *allocator)
{
    test_env *e = calloc(1, sizeof *e);
    if (!e)
        return -1;
    glint_context_desc d = GLINT_CONTEXT_DESC_INIT;
    if (allocator)
        d.allocator = *allocator;
    d.log = capture;
    d.log_user = e;
    d.log_level = GLINT_LOG_LEVEL_WARNING;
    d.device = getenv("GLINT_DEVICE");
    if (glint_context_create(&d, &e->ctx) != GLINT_OK) {
        fprintf(stderr, "no OpenCL device: %s\n", e->last_error);
        free(e);
        return -1;
    }
    *state = e;
    return 0;
}

int test_env_teardown(void **state)
{
    test_env *e = *state;
    glint_context_destroy(e->ctx);
    free(e);
    return 0;
}

void test_env_clear(test_env *e)
{
    e->errors = e->warnings = 0;
    e->last_code = GLINT_OK;
    e->last_error[0] = e->last_warning[0] = 0;
}

void test_ortho_pixels(glint_scene *s, uint32_t w, uint32_t h)
{
    float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 100, 1};
    glint_camera_desc c = GLINT_CAMERA_DESC_INIT;
    c.type = GLINT_CAMERA_TYPE_ORTHOGRAPHIC;
    c.transform = m;
    c.ymag = h / 2.0f;
    c.znear = 1;
    c.zfar = 200;
    assert_int_equal(glint_scene_set_camera(s, &c), GLINT_OK);
}

void test_add_screen_tris(glint_scene *s, uint32_t w, uint32_t h, const double *xy, uint32_t ntri,
                          float z, uint32_t mat, const float *colors)
{
    uint32_t nv = ntri * 3;
    float *p = malloc(nv * 3 * sizeof *p), *n = malloc(nv * 3 * sizeof *n);
    assert_non_null(p);
    assert_non_null(n);
    for (uint32_t i = 0; i < nv; ++i) {
        p[3 * i] = (float)(xy[2 * i] - w / 2.0);
        p[3 * i + 1] = (float)(h / 2.0 - xy[2 * i + 1]);
        p[3 * i + 2] = z;
        n[3 * i] = n[3 * i + 1] = 0;
        n[3 * i + 2] = 1;
    }
    glint_mesh_desc m = GLINT_MESH_DESC_INIT;
    m.vertex_count = nv;
    m.positions = p;
    m.normals = n;
    m.colors = colors;
    m.material = mat;
    assert_int_equal(glint_scene_add_mesh(s, &m), GLINT_OK);
    free(p);
    free(n);
}

uint32_t test_flat_material(glint_scene *s)
{
    glint_material_desc md = GLINT_MATERIAL_DESC_INIT;
    md.kd[0] = md.kd[1] = md.kd[2] = 1;
    uint32_t id;
    assert_int_equal(glint_scene_add_material(s, &md, &id), GLINT_OK);
    return id;
}

void test_add_front_light(glint_scene *s)
{
    glint_light_desc l = GLINT_LIGHT_DESC_INIT;
    l.type = GLINT_LIGHT_TYPE_DIRECTIONAL;
    l.direction[2] = -1;
    l.intensity = 1;
    assert_int_equal(glint_scene_add_light(s, &l), GLINT_OK);
}

glint_frame *test_render(test_env *e, glint_scene *s, uint32_t w, uint32_t h,
                         const glint_render_desc *desc)
{
    return test_render_with(e, s, w, h, desc, NULL);
}

glint_frame *test_render_with(test_env *e, glint_scene *s, uint32_t w, uint32_t h,
                              const glint_render_desc *desc, const glint_kernel_features *extra)
{
    glint_frame *f;
    glint_frame_desc fd = {sizeof(glint_frame_desc), w, h};
    assert_int_equal(glint_frame_create(e->ctx, &fd, &f), GLINT_OK);
    glint_result r = extra ? glint__render(e->ctx, s, desc, f, extra) : glint_render(e->ctx, s, desc, f);
    if (r != GLINT_OK)
        print_error("render: %s: %s\n", glint_result_name(r), e->last_error);
    assert_int_equal(r, GLINT_OK);
    return f;
}

void test_coverage(test_env *e, glint_scene *s, uint32_t w, uint32_t h, float *out)
{
    glint_kernel_features extra = {0};
    extra.coverage = true;
    glint_frame *f = test_render_with(e, s, w, h, NULL, &extra);
    glint_image im = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB_LINEAR, &im), GLINT_OK);
    const float *rgb = im.data;
    for (size_t i = 0; i < (size_t)w * h; ++i)
        out[i] = rgb[3 * i];
    glint_frame_destroy(f);
}

float *test_vertex_out(test_env *e, const glint_scene *s, const glint_frame *f)
{
    const size_t st = s->d_vstride;
    float *vout = calloc(st * GLINT_VOUT_FIELDS, sizeof *vout);
    assert_non_null(vout);
    glint_kernel_features kf;
    glint__scene_kernel_features(s, &kf);
    /* one-sided programs write only the front fields: the rest stays zero */
    size_t fields = kf.two_sided ? GLINT_VOUT_FIELDS : GLINT_VOUT_FIELDS_ONE_SIDED;
    assert_int_equal(clEnqueueReadBuffer(e->ctx->queue, f->vout.d_vout, CL_TRUE, 0,
                                         st * fields * sizeof *vout, vout, 0, NULL, NULL),
                     CL_SUCCESS);
    return vout;
}

glint_render_stats test_stats(const glint_frame *f)
{
    glint_render_stats st = GLINT_RENDER_STATS_INIT;
    assert_int_equal(glint_frame_get_stats(f, &st), GLINT_OK);
    return st;
}

uint8_t *test_rgb8_copy(glint_frame *f)
{
    glint_image im = GLINT_IMAGE_INIT;
    assert_int_equal(glint_frame_get_image(f, GLINT_IMAGE_KIND_RGB8, &im), GLINT_OK);
    const size_t n = (size_t)im.width * im.height * 3;
    uint8_t *c = malloc(n);
    assert_non_null(c);
    memcpy(c, im.data, n);
    return c;
}

uint8_t *test_encode_planes(glint_context *ctx, uint32_t w, uint32_t h, const float *planes,
                            float gamma)
{
    const size_t px = (size_t)w * h;
    float *rgb = malloc(px * 3 * sizeof *rgb);
    assert_non_null(rgb);
    for (size_t i = 0; i < px; ++i)
        for (int c = 0; c < 3; ++c)
            rgb[3 * i + c] = planes[c * px + i];
    glint_encode_desc d = GLINT_ENCODE_DESC_INIT;
    d.gamma = gamma;
    uint8_t *out, *copy = malloc(px * 3);
    uint32_t ow, oh;
    assert_non_null(copy);
    assert_int_equal(glint_image_encode(ctx, &d, w, h, rgb, &out, &ow, &oh), GLINT_OK);
    assert_true(ow == w && oh == h);
    memcpy(copy, out, px * 3);
    glint_free(ctx, out);
    free(rgb);
    return copy;
}

bool test_ground_hit(double yfov, uint32_t w, uint32_t h, uint32_t x, uint32_t y, double *hx,
                     double *hz)
{
    double t = tan(yfov / 2), aspect = (double)w / h;
    double dx = ((x + 0.5) / w * 2 - 1) * t * aspect, dy = (1 - (y + 0.5) / h * 2) * t;
    if (!(dy < 0))
        return false;
    double k = -1 / dy; /* the ray (dx, dy, -1) scaled to reach y = -1 */
    *hx = dx * k;
    *hz = -k;
    return true;
}

/* ------------------------------------------------------------ files */

uint8_t *test_read_file(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        fail_msg("cannot open %s", path);
    assert_int_equal(fseek(f, 0, SEEK_END), 0);
    long n = ftell(f);
    assert_true(n >= 0);
    rewind(f);
    uint8_t *data = malloc((size_t)n + 1);
    assert_non_null(data);
    assert_int_equal(fread(data, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    data[n] = 0;
    *size = (size_t)n;
    return data;
}

uint8_t *test_read_png(const char *path, uint32_t *w, uint32_t *h)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    assert_non_null(png);
    png_infop info = png_create_info_struct(png);
    assert_non_null(info);
    uint8_t *volatile pixels = NULL;
    png_bytep *volatile rows = NULL;
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, NULL);
        fclose(f);
        free(pixels);
        free(rows);
        fail_msg("libpng could not read %s", path);
    }
    png_init_io(png, f);
    png_read_info(png, info);
    *w = png_get_image_width(png, info);
    *h = png_get_image_height(png, info);
    assert_int_equal(png_get_bit_depth(png, info), 8);
    assert_int_equal(png_get_color_type(png, info), PNG_COLOR_TYPE_RGB);
    assert_int_equal(png_get_interlace_type(png, info), PNG_INTERLACE_NONE);
    assert_int_equal(png_get_rowbytes(png, info), (size_t)*w * 3);
    pixels = malloc((size_t)*w * *h * 3);
    rows = malloc(*h * sizeof *rows);
    assert_non_null(pixels);
    assert_non_null(rows);
    for (uint32_t y = 0; y < *h; y++)
        rows[y] = pixels + (size_t)y * *w * 3;
    png_read_image(png, rows);
    png_read_end(png, NULL); /* checks the trailing chunks' CRCs too */
    png_destroy_read_struct(&png, &info, NULL);
    fclose(f);
    free(rows);
    return pixels;
}

/* ------------------------------------------------------------ glTF in memory */

static char *base64(const unsigned char *d, size_t n)
{
    static const char tab[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    char *out = malloc(4 * ((n + 2) / 3) + 1), *o = out;
    assert_non_null(out);
    for (size_t i = 0; i < n; i += 3) {
        uint32_t v = (uint32_t)d[i] << 16 | (i + 1 < n ? (uint32_t)d[i + 1] << 8 : 0) |
                     (i + 2 < n ? d[i + 2] : 0);
        *o++ = tab[v >> 18 & 63];
        *o++ = tab[v >> 12 & 63];
        *o++ = i + 1 < n ? tab[v >> 6 & 63] : '=';
        *o++ = i + 2 < n ? tab[v & 63] : '=';
    }
    *o = 0;
    return out;
}

char *test_with_buffer(const char *json, const void *buf, size_t n)
{
    static const char prefix[] = "data:application/octet-stream;base64,";
    char *b64 = base64(buf, n), len[32];
    snprintf(len, sizeof len, "%zu", n);
    size_t cap = strlen(json) + 1;
    for (const char *p = json; (p = strchr(p, '@')); ++p)
        cap += sizeof prefix + strlen(b64) + sizeof len; /* room for either */
    char *out = malloc(cap), *o = out;
    assert_non_null(out);
    for (const char *p = json; *p;) {
        if (!strncmp(p, "@URI@", 5)) {
            o += sprintf(o, "%s%s", prefix, b64);
            p += 5;
        } else if (!strncmp(p, "@LEN@", 5)) {
            o += sprintf(o, "%s", len);
            p += 5;
        } else {
            *o++ = *p++;
        }
    }
    *o = 0;
    free(b64);
    return out;
}

/* ------------------------------------------------------------ random numbers, allocation */

uint32_t test_rng_u24(test_rng *r)
{
    r->state = r->state * 1664525u + 1013904223u;
    return r->state >> 8;
}

uint32_t test_rng_u32(test_rng *r)
{
    const uint32_t hi = test_rng_u24(r);
    return hi << 8 | test_rng_u24(r) >> 16;
}

double test_rng_unit(test_rng *r)
{
    return test_rng_u24(r) / 16777216.0;
}

static void *test_alloc_fn(void *user, size_t size)
{
    test_alloc *a = user;
    if (++a->allocs == a->fail_at)
        return NULL;
    void *p = malloc(size);
    a->live += p != NULL;
    return p;
}

static void test_free_fn(void *user, void *p)
{
    test_alloc *a = user;
    if (p) {
        a->frees++;
        a->live--;
    }
    free(p);
}

glint_allocator test_alloc_hooks(test_alloc *a)
{
    glint_allocator h = {test_alloc_fn, test_free_fn, a};
    return h;
}
