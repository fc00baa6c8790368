#include <sim/camera_renderer.h>

#include <GL/osmesa.h>
#include <dlfcn.h>
#include <mujoco/mujoco.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <vector>

namespace pushflow::sim {

struct CameraRenderer::Impl {
  bool shadows = false;  // the colour pass draws shadows
  OSMesaContext gl = nullptr;
  std::vector<unsigned char> gl_buffer;  // OSMesa's window-system buffer; MuJoCo draws into its own offscreen FBO
  int width = 0, height = 0;  // the image delivered
  int render_height = 0;      // the rows drawn: height, or more or fewer when fx != fy (square pixels)
  camera::PinholeCamera k;
  const mjModel* model = nullptr;
  int box_geom = -1, floor_geom = -1;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  bool scene_made = false, context_made = false;
  cv::Mat read_rgb, read_depth;  // bottom-up, as OpenGL returns them

  ~Impl() {
    if (gl) make_current();
    if (context_made) mjr_freeContext(&context);
    if (scene_made) mjv_freeScene(&scene);
    if (gl) {
      release_current();
      OSMesaDestroyContext(gl);
    }
  }
  bool make_current() {
    return OSMesaMakeCurrent(gl, gl_buffer.data(), GL_UNSIGNED_BYTE, width, render_height) == GL_TRUE;
  }
  // Releases the context from this thread, so that the next render() may run on another one.
  static void release_current() { OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0); }
  // One render pass; segmentation pass draws every geom in its id colour. `appearance` (may be null) changes the
  // abstract scene that mjv_updateScene made from the model, so the shared model is never written to.
  void draw(mjData* data, bool segmentation, const SceneAppearance* appearance = nullptr) {
    scene.flags[mjRND_SEGMENT] = segmentation;
    scene.flags[mjRND_IDCOLOR] = segmentation;
    scene.flags[mjRND_SHADOW] = shadows && !segmentation;  // the unlit id colours need no shadow map
    mjv_updateScene(model, data, &option, nullptr, &camera, mjCAT_ALL, &scene);
    set_frustum_from_K();
    if (appearance) apply(*appearance);
    const mjrRect viewport{0, 0, width, render_height};
    mjr_render(viewport, &scene, &context);
  }
  // MuJoCo 2.2 makes a symmetric frustum from the camera's fovy. Replace it with the one K asks for, so the
  // principal point may lie anywhere: the top and bottom planes give fy and cy, frustum_center gives cx, and
  // mjr_render derives the half width from the viewport's aspect ratio, which makes the horizontal focal length
  // equal the vertical one of the drawn rows. Drawn at render_height rows, that focal length is fx; resampling to
  // height rows then gives fy. K counts from pixel centres, as OpenCV does (pixel (c, r) covers [c - 0.5, c + 0.5)),
  // while OpenGL's viewport runs from the pixels' outer edge: measured from that edge the principal point lies at
  // (cx + 0.5, cy + 0.5).
  void set_frustum_from_K() {
    const double f = k.fx;                                            // of the drawn rows
    const double cx_edge = k.cx + 0.5;                                // from the image's left edge
    const double cy_drawn_edge = (k.cy + 0.5) * render_height / height;  // from the top edge, in drawn rows
    for (mjvGLCamera& cam : scene.camera) {
      const double n = cam.frustum_near;
      cam.frustum_top = static_cast<float>(n * cy_drawn_edge / f);
      cam.frustum_bottom = static_cast<float>(-n * (render_height - cy_drawn_edge) / f);
      cam.frustum_center = static_cast<float>(n * (0.5 * width - cx_edge) / f);
    }
  }
  // mjv_updateScene copies the floor material's rgba and texrepeat into its mjvGeom, the lights' colours from the
  // model (the headlight's from vis.headlight) and the sun's direction from mjData light_xdir into scene.lights;
  // mjr_render reads only the scene.
  void apply(const SceneAppearance& a) {
    for (int i = 0; i < scene.ngeom; ++i) {
      mjvGeom& g = scene.geoms[i];
      if (g.objtype != mjOBJ_GEOM || g.objid != floor_geom) continue;
      if (a.floor_tint_rgb)
        for (int c = 0; c < 3; ++c) g.rgba[c] *= (*a.floor_tint_rgb)[c];
      if (a.floor_texrepeat_scale)
        for (int c = 0; c < 2; ++c) g.texrepeat[c] *= *a.floor_texrepeat_scale;
    }
    for (int i = 0; i < scene.nlight; ++i) {
      mjvLight& light = scene.lights[i];
      if (light.headlight) {
        if (a.headlight_ambient)
          for (int c = 0; c < 3; ++c) light.ambient[c] = *a.headlight_ambient;
      } else if (light.directional) {
        if (a.sun_direction_W)
          for (int c = 0; c < 3; ++c) light.dir[c] = (*a.sun_direction_W)[c];
        if (a.sun_diffuse)
          for (int c = 0; c < 3; ++c) light.diffuse[c] = *a.sun_diffuse;
      }
    }
  }
  void read(bool want_rgb, bool want_depth) {
    const mjrRect viewport{0, 0, width, render_height};
    mjr_readPixels(want_rgb ? read_rgb.data : nullptr, want_depth ? reinterpret_cast<float*>(read_depth.data) : nullptr,
                   viewport, &context);
  }
  // The segmentation colour of the box's visual geom in the last drawn scene (-1 if it is not drawn).
  int box_segment_colour() const {
    for (int i = 0; i < scene.ngeom; ++i) {
      const mjvGeom& g = scene.geoms[i];
      if (g.objtype == mjOBJ_GEOM && g.objid == box_geom) return g.segid + 1;
    }
    return -1;
  }
};

CameraRenderer::CameraRenderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
CameraRenderer::~CameraRenderer() = default;

Status CameraRenderer::create(const PushWorld& world, std::unique_ptr<CameraRenderer>* renderer) {
  // MuJoCo looks its OpenGL entry points up in the process's global symbol scope and takes GLX's when libGLX is
  // there (OpenCV pulls it in). When this code lives in a plugin loaded with RTLD_LOCAL, OSMesa is not in that
  // scope and GLX wins, which fails without an X display. Promote the already loaded OSMesa to the global scope.
  PF_CHECK(dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_GLOBAL | RTLD_NOLOAD) != nullptr ||
           dlopen("libOSMesa.so", RTLD_NOW | RTLD_GLOBAL) != nullptr)
      << "cannot load OSMesa (libOSMesa.so.8) into the global symbol scope: " << dlerror();
  auto impl = std::make_unique<Impl>();
  impl->k = world.intrinsics();
  impl->width = impl->k.width;
  impl->height = impl->k.height;
  impl->render_height = world.config().camera.render_height_px();
  impl->model = world.mujoco_model();
  impl->box_geom = world.box_visual_geom_id();
  impl->floor_geom = world.floor_geom_id();
  impl->gl = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  PF_CHECK(impl->gl != nullptr) << "cannot create an OSMesa (software OpenGL) context";
  impl->gl_buffer.resize(static_cast<size_t>(impl->width) * impl->render_height * 4);
  PF_CHECK(impl->make_current()) << "cannot make the OSMesa context current at " << impl->width << "x"
                                 << impl->render_height;

  mjv_defaultScene(&impl->scene);
  mjv_defaultCamera(&impl->camera);
  mjv_defaultOption(&impl->option);
  mjr_defaultContext(&impl->context);
  mjv_makeScene(impl->model, &impl->scene, 200);
  impl->scene_made = true;
  mjr_makeContext(impl->model, &impl->context, mjFONTSCALE_50);
  impl->context_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &impl->context);
  PF_CHECK(impl->context.currentBuffer == mjFB_OFFSCREEN) << "the OpenGL context has no offscreen framebuffer";
  PF_CHECK(impl->context.offWidth >= impl->width && impl->context.offHeight >= impl->render_height)
      << "offscreen framebuffer " << impl->context.offWidth << "x" << impl->context.offHeight << " is smaller than "
      << impl->width << "x" << impl->render_height;

  // Bilinear filtering within one mipmap level instead of MuJoCo's trilinear: the software rasterizer spends most
  // of a frame sampling the floor texture.
  for (int i = 0; i < impl->context.ntexture; ++i) {
    if (impl->context.textureType[i] != mjTEXTURE_2D) continue;
    glBindTexture(GL_TEXTURE_2D, impl->context.texture[i]);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  }
  Impl::release_current();
  impl->camera.type = mjCAMERA_FIXED;
  impl->camera.fixedcamid = world.camera_id();
  for (int f : {mjRND_SHADOW, mjRND_REFLECTION, mjRND_SKYBOX, mjRND_FOG, mjRND_WIREFRAME}) impl->scene.flags[f] = 0;
  impl->shadows = world.config().clutter.shadows;  // off for speed, unless the scene asks
  impl->read_rgb.create(impl->render_height, impl->width, CV_8UC3);
  impl->read_depth.create(impl->render_height, impl->width, CV_32FC1);
  renderer->reset(new CameraRenderer(std::move(impl)));
  return Status::Ok();
}

Status CameraRenderer::render(PushWorld& world, const RenderRequest& request, RenderedFrame* frame) {
  Impl& r = *impl_;
  PF_CHECK(world.mujoco_model() == r.model) << "render() was given a different world than create()";
  PF_CHECK(r.make_current()) << "cannot make the OSMesa context current";
  struct Release {
    ~Release() { Impl::release_current(); }
  } release_on_return;
  *frame = RenderedFrame();
  bool depth_read = false;
  if (request.rgb) {
    r.draw(world.mujoco_data(), /*segmentation=*/false, request.appearance);
    r.read(/*want_rgb=*/true, request.depth);
    depth_read = request.depth;
    cv::flip(r.read_rgb, frame->rgb, 0);
  }
  if (request.mask) {
    r.draw(world.mujoco_data(), /*segmentation=*/true);
    r.read(/*want_rgb=*/true, request.depth && !depth_read);
    depth_read = depth_read || request.depth;
    const int box_colour = r.box_segment_colour();
    frame->mask.create(r.render_height, r.width, CV_8UC1);
    for (int row = 0; row < r.render_height; ++row) {
      const unsigned char* src = r.read_rgb.ptr<unsigned char>(r.render_height - 1 - row);
      unsigned char* dst = frame->mask.ptr<unsigned char>(row);
      for (int col = 0; col < r.width; ++col, src += 3)
        dst[col] = (src[0] + 256 * src[1] + 65536 * src[2]) == box_colour ? 255 : 0;
    }
  }
  if (request.depth) {
    if (!depth_read) {
      r.draw(world.mujoco_data(), /*segmentation=*/true);
      r.read(/*want_rgb=*/false, /*want_depth=*/true);
    }
    // OpenGL depth is non-linear in [0, 1]; invert the perspective mapping to metres along z_C. The planes are the
    // model's as it is now: mj_setConst (a trial's new mass) recomputes its extent, and the drawing follows it.
    const double zn = r.model->vis.map.znear * r.model->stat.extent, zf = r.model->vis.map.zfar * r.model->stat.extent;
    frame->depth.create(r.render_height, r.width, CV_32FC1);
    for (int row = 0; row < r.render_height; ++row) {
      const float* src = r.read_depth.ptr<float>(r.render_height - 1 - row);
      float* dst = frame->depth.ptr<float>(row);
      for (int col = 0; col < r.width; ++col) {
        const double d = src[col];
        dst[col] = d >= 1.0 ? 0.0f : static_cast<float>(zn / (1.0 - d * (1.0 - zn / zf)));
      }
    }
  }
  if (r.render_height != r.height) {
    const cv::Size size(r.width, r.height);
    if (!frame->rgb.empty()) cv::resize(frame->rgb, frame->rgb, size, 0, 0, cv::INTER_AREA);
    // INTER_NEAREST_EXACT samples the drawn row whose centre is nearest (INTER_NEAREST rounds down, half a row off).
    if (!frame->mask.empty()) cv::resize(frame->mask, frame->mask, size, 0, 0, cv::INTER_NEAREST_EXACT);
    if (!frame->depth.empty()) cv::resize(frame->depth, frame->depth, size, 0, 0, cv::INTER_NEAREST_EXACT);
  }
  return Status::Ok();
}

}  // namespace pushflow::sim
