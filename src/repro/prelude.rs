//! The fixed part of the emitted C program: EGL surfaceless set-up, error and framebuffer
//! checks, shader building, and the texel check against the allowed sets.

/// Includes, helpers and `setup(width, height)`. Exit status 3: no EGL/GL driver; 2: the set-up
/// failed (no verdict); 1: diagnostics (GL errors, framebuffer status) or a texel outside what the
/// oracle allows; 0: PASS.
pub const PRELUDE: &str = r#"#define GL_GLEXT_PROTOTYPES 1
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Helpers a scene may not use. */
#define UMBRA_HELPER static __attribute__((unused))

#ifndef EGL_PLATFORM_SURFACELESS_MESA
#define EGL_PLATFORM_SURFACELESS_MESA 0x31DD
#endif

UMBRA_HELPER void die(const char *what) {
    fprintf(stderr, "setup failed: %s (EGL error 0x%x, GL error 0x%x)\n", what, eglGetError(),
            glGetError());
    exit(2);
}

/* No EGL/GL driver to run on (exit 3): nothing was tested. */
UMBRA_HELPER void no_driver(const char *what) {
    fprintf(stderr, "no GL driver: %s (EGL error 0x%x)\n", what, eglGetError());
    exit(3);
}

/* Diagnostics as the harness records them: GL errors after the command, then the status of
 * each framebuffer the command bound when it is not complete. */
#define DRAW_STATUS 0x10000
#define READ_STATUS 0x20000

UMBRA_HELPER int collect_errors(int *obs, int n) {
    GLenum e;
    while ((e = glGetError()) != GL_NO_ERROR && n < 16) obs[n++] = (int)e;
    return n;
}

UMBRA_HELPER int collect_status(int *obs, int n, GLenum target, int tag) {
    GLenum s = glCheckFramebufferStatus(target);
    if (s != GL_FRAMEBUFFER_COMPLETE && n < 16) obs[n++] = tag | (int)s;
    return n;
}

/* `allowed`: the number of alternatives, then each as its length and its codes. */
UMBRA_HELPER void check_diagnostics(int command, const char *what, const int *obs, int n,
                                    const int *allowed) {
    const int *a = allowed + 1;
    for (int k = 0; k < allowed[0]; k++) {
        int len = a[0], same = len == n;
        for (int j = 0; j < len && same; j++) same = a[1 + j] == obs[j];
        if (same) return;
        a += 1 + len;
    }
    printf("FAIL: commands[%d] (%s) reported", command, what);
    if (n == 0) printf(" nothing");
    for (int j = 0; j < n; j++)
        printf(" %s0x%x", obs[j] & READ_STATUS ? "read framebuffer status " : obs[j] & DRAW_STATUS ? "draw framebuffer status " : "GL error ", obs[j] & 0xFFFF);
    printf("; the oracle allows other diagnostics here (see the table of commands[%d])\n", command);
    exit(1);
}

UMBRA_HELPER void setup(int width, int height) {
    PFNEGLGETPLATFORMDISPLAYEXTPROC get_display =
        (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
    if (!get_display) no_driver("eglGetPlatformDisplayEXT is missing");
    EGLDisplay dpy = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
    if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, NULL, NULL)) no_driver("eglInitialize");
    if (!eglBindAPI(EGL_OPENGL_API)) no_driver("eglBindAPI(EGL_OPENGL_API)");
    const EGLint want[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                           EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8,
                           EGL_DEPTH_SIZE, 24, EGL_STENCIL_SIZE, 8, EGL_NONE};
    EGLConfig configs[256];
    EGLint n = 0;
    if (!eglChooseConfig(dpy, want, configs, 256, &n) || n == 0) no_driver("no RGBA8/D24S8 pbuffer config");
    /* The first config with exactly these sizes (the list may start with deeper ones). */
    EGLConfig config = NULL;
    for (EGLint i = 0; i < n && !config; i++) {
        static const EGLint exact[][2] = {{EGL_RED_SIZE, 8}, {EGL_GREEN_SIZE, 8}, {EGL_BLUE_SIZE, 8},
                                          {EGL_ALPHA_SIZE, 8}, {EGL_DEPTH_SIZE, 24}, {EGL_STENCIL_SIZE, 8}};
        int ok = 1;
        for (int k = 0; k < 6; k++) {
            EGLint v = -1;
            eglGetConfigAttrib(dpy, configs[i], exact[k][0], &v);
            ok = ok && v == exact[k][1];
        }
        if (ok) config = configs[i];
    }
    if (!config) die("no config with exactly RGBA8, depth 24, stencil 8");
    const EGLint ctx_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                  EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                  EGL_NONE};
    EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, ctx_attribs);
    if (ctx == EGL_NO_CONTEXT) no_driver("eglCreateContext (GL 3.3 core)");
    const EGLint pb_attribs[] = {EGL_WIDTH, width, EGL_HEIGHT, height, EGL_NONE};
    EGLSurface pb = eglCreatePbufferSurface(dpy, config, pb_attribs);
    if (pb == EGL_NO_SURFACE) die("eglCreatePbufferSurface");
    if (!eglMakeCurrent(dpy, pb, pb, ctx)) die("eglMakeCurrent");
    fprintf(stderr, "GL_RENDERER: %s\nGL_VERSION: %s\n", (const char *)glGetString(GL_RENDERER),
            (const char *)glGetString(GL_VERSION));
    /* The IR's depth convention: clip z in [0, w] maps to window z = n + (f - n) * z / w. */
    glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
    if (glGetError() != GL_NO_ERROR) die("glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE)");
    /* Read-backs report what an image holds: the initial GL_FIXED_ONLY clamps SNORM to [0, 1]. */
    glClampColor(GL_CLAMP_READ_COLOR, GL_FALSE);
    if (glGetError() != GL_NO_ERROR) die("glClampColor(GL_CLAMP_READ_COLOR, GL_FALSE)");
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    GLuint vao, vbo;
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(1, &vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    if (glGetError() != GL_NO_ERROR) die("vertex array and buffer");
}

UMBRA_HELPER GLuint link_program(const char *vs, const char *fs) {
    const char *src[2] = {vs, fs};
    GLenum kind[2] = {GL_VERTEX_SHADER, GL_FRAGMENT_SHADER};
    GLuint p = glCreateProgram();
    char log[4096];
    for (int i = 0; i < 2; i++) {
        GLuint s = glCreateShader(kind[i]);
        GLint ok = 0;
        glShaderSource(s, 1, &src[i], NULL);
        glCompileShader(s);
        glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
        if (!ok) {
            glGetShaderInfoLog(s, sizeof log, NULL, log);
            fprintf(stderr, "%s\n%s\n", log, src[i]);
            die("shader compile");
        }
        glAttachShader(p, s);
    }
    GLint ok = 0;
    glLinkProgram(p);
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        glGetProgramInfoLog(p, sizeof log, NULL, log);
        fprintf(stderr, "%s\n", log);
        die("program link");
    }
    return p;
}

/* Each distinct pair of sources is compiled and linked once, then reused, as the harness's
 * worker keeps its linked programs: building a program between two commands changes what the
 * driver does in between (a driver bug that needs a warm program may hide otherwise). */
#define UMBRA_MAX_PROGRAMS 64
static const char *umbra_program_vs[UMBRA_MAX_PROGRAMS], *umbra_program_fs[UMBRA_MAX_PROGRAMS];
static GLuint umbra_programs[UMBRA_MAX_PROGRAMS];
static int umbra_program_count;

UMBRA_HELPER GLuint program(const char *vs, const char *fs) {
    for (int i = 0; i < umbra_program_count; i++)
        if (!strcmp(umbra_program_vs[i], vs) && !strcmp(umbra_program_fs[i], fs))
            return umbra_programs[i];
    GLuint p = link_program(vs, fs);
    if (umbra_program_count < UMBRA_MAX_PROGRAMS) {
        umbra_program_vs[umbra_program_count] = vs;
        umbra_program_fs[umbra_program_count] = fs;
        umbra_programs[umbra_program_count++] = p;
    }
    return p;
}

/* Vertices: position then `varyings` vec4s, interleaved; attribute i + 1 is varying i. */
UMBRA_HELPER void draw(const float *data, int vertices, int varyings) {
    int floats = 4 * (1 + varyings);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(sizeof(float) * floats * vertices), data, GL_STREAM_DRAW);
    for (int a = 0; a < 16; a++) {
        if (a <= varyings) {
            glEnableVertexAttribArray(a);
            glVertexAttribPointer(a, 4, GL_FLOAT, GL_FALSE, floats * 4, (const void *)(size_t)(a * 16));
        } else {
            glDisableVertexAttribArray(a);
        }
    }
    glDrawArrays(GL_TRIANGLES, 0, vertices);
}

/* Allowed sets: set s is alternatives first[s] .. first[s] + count[s] - 1; a texel passes when
 * one alternative holds every channel within [lo, hi]. */
struct alternative {
    double lo[4], hi[4];
};

UMBRA_HELPER void check_texels(int command, const char *what, int w, int h, int channels,
                         const double *values, const struct alternative *alts, const int *first,
                         const int *count, const unsigned short *texel_set) {
    for (int y = 0; y < h; y++) {
        for (int x = 0; x < w; x++) {
            int i = y * w + x, s = texel_set[i], ok = 0;
            const double *v = values + (size_t)i * channels;
            for (int a = first[s]; a < first[s] + count[s] && !ok; a++) {
                int all = 1;
                for (int c = 0; c < channels; c++)
                    all = all && alts[a].lo[c] <= v[c] && v[c] <= alts[a].hi[c];
                ok = all;
            }
            if (!ok) {
                printf("FAIL: commands[%d] (%s): texel (%d,%d) (lower-left origin) is (", command, what, x, y);
                for (int c = 0; c < channels; c++) printf("%s%.9g", c ? ", " : "", v[c]);
                printf("); allowed:");
                for (int a = first[s]; a < first[s] + count[s]; a++) {
                    printf(" (");
                    for (int c = 0; c < channels; c++)
                        printf("%s[%.9g, %.9g]", c ? ", " : "", alts[a].lo[c], alts[a].hi[c]);
                    printf(")");
                }
                printf("\n");
                exit(1);
            }
        }
    }
}
"#;
