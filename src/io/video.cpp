#include "covsim/io/video.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <condition_variable>
#include <cstdarg>
#include <cstdio>
#include <deque>
#include <iterator>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <utility>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/log.h>
#include <libswscale/swscale.h>
}

#include "covsim/io/output_dir.hpp"
#include "covsim/io/png.hpp"

namespace fs = std::filesystem;

namespace covsim {
namespace {

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

std::string size_string(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// What libav last logged as an error on this thread: its return codes alone ("Invalid
// argument") rarely say which parameter it refused. Nothing is printed: x264 alone would
// write a dozen lines of statistics per video to the run's terminal.
thread_local std::string t_libav_error;

void libav_log(void* avcl, int level, const char* fmt, va_list args) {
  if (level > AV_LOG_ERROR) return;
  char line[1024];
  int print_prefix = 1;
  av_log_format_line2(avcl, level, fmt, args, line, sizeof line, &print_prefix);
  std::string s(line);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  t_libav_error = s;
}

void quiet_libav() {
  static std::once_flag once;
  std::call_once(once, [] { av_log_set_callback(libav_log); });
}

// "call: reason (what libav logged)"; clears the log, so the next failure says only its own.
std::string libav_reason(const char* call, int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  std::string r = std::string(call) + ": " + text;
  if (!t_libav_error.empty()) r += " (" + t_libav_error + ")";
  t_libav_error.clear();
  return r;
}

void check_av(int code, const char* call) {
  if (code < 0) throw std::runtime_error(libav_reason(call, code));
}

struct CodecContextFree {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameFree {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketFree {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct SwsFree {
  void operator()(SwsContext* s) const { sws_freeContext(s); }
};
struct OutputFree {
  void operator()(AVFormatContext* f) const {
    if (f->pb != nullptr) avio_closep(&f->pb);
    avformat_free_context(f);
  }
};
struct InputFree {
  void operator()(AVFormatContext* f) const { avformat_close_input(&f); }
};
using CodecContextPtr = std::unique_ptr<AVCodecContext, CodecContextFree>;
using FramePtr = std::unique_ptr<AVFrame, FrameFree>;
using PacketPtr = std::unique_ptr<AVPacket, PacketFree>;
using SwsPtr = std::unique_ptr<SwsContext, SwsFree>;
using OutputPtr = std::unique_ptr<AVFormatContext, OutputFree>;
using InputPtr = std::unique_ptr<AVFormatContext, InputFree>;

// Opens `file` for reading (as `format`, or probed when null); throws the reason.
InputPtr open_input(const fs::path& file, const char* format) {
  quiet_libav();
  AVFormatContext* raw = nullptr;
  const AVInputFormat* in = format != nullptr ? av_find_input_format(format) : nullptr;
  check_av(avformat_open_input(&raw, file.c_str(), in, nullptr), "avformat_open_input");
  return InputPtr(raw);
}

// A codec the constructor may choose, and what it takes.
struct Choice {
  const char* fourcc;
  const char* ext;
  const char* muxer;
  const char* encoder;  // libavcodec's name
  bool even;            // 4:2:0 in MP4: an even width and height
  int max_side;         // the encoder's limit on width and height
  bool h264;            // the level limit on macroblocks applies
};
constexpr Choice kChoices[] = {{"avc1", ".mp4", "mp4", "libx264", true, 16384, true},
                               {"mp4v", ".mp4", "mp4", "mpeg4", true, 8190, false},
                               {"MJPG", ".avi", "avi", "mjpeg", false, 65535, false}};
// H.264's largest level (6.2) holds frames of up to 139,264 16 x 16 macroblocks (8192 x 4320).
constexpr std::int64_t kH264MaxMacroblocks = 139264;

int encoded_side(const Choice& c, int side) { return c.even ? side + (side & 1) : side; }

// Why `c` cannot hold frames of w x h, or empty when it can.
std::string too_large(const Choice& c, int w, int h) {
  bool fits = w <= c.max_side && h <= c.max_side;
  if (fits && c.h264) {
    const std::int64_t macroblocks = static_cast<std::int64_t>((encoded_side(c, w) + 15) / 16) *
                                     static_cast<std::int64_t>((encoded_side(c, h) + 15) / 16);
    fits = macroblocks <= kH264MaxMacroblocks;
  }
  if (fits) return {};
  return "size " + size_string(w, h) + " is too large for " + c.fourcc + " (at most " +
         std::to_string(c.max_side) + " a side" +
         (c.h264 ? ", " + std::to_string(kH264MaxMacroblocks) + " macroblocks of 16 x 16" : "") +
         ")";
}

// The H.264 encoder's settings, measured with BM_RobotCameras (docs/worlds-and-rendering.md,
// "Camera frames and video"; CPU per 960 x 480 mosaic beside 11-15 ms of llvmpipe rendering):
// veryfast 4.8 ms and 39 kB per 10 s of video; superfast 3.6 ms, 85 kB; ultrafast 2.0 ms, 255 kB;
// tune zerolatency (no B-frames, no lookahead) 3.9 ms, 84 kB; two frame threads 5.4 ms and no
// faster on two cores. veryfast keeps the full path above 70 % of bare rendering with files
// a sixth of ultrafast's. CRF 23 is x264's default quality; one thread, because a run keeps
// both cores busy with the simulation, llvmpipe and the other video.
constexpr const char* kX264Preset = "veryfast";
constexpr const char* kX264Crf = "23";
constexpr int kX264Threads = 1;
// MPEG-4 part 2 and Motion-JPEG at a fixed quantiser (2 is best, 31 worst).
constexpr int kMpeg4Quantiser = 4;
constexpr int kMjpegQuantiser = 3;
// A keyframe every this many seconds of video, so that players seek fast.
constexpr double kKeyframeSeconds = 10.0;
// The queue of frames waiting for the encoder: at most this many, and this many bytes.
constexpr std::size_t kQueueFrames = 8;
constexpr std::size_t kQueueBytes = std::size_t{64} << 20;

// One open output file and its encoder: used by one thread at a time (the constructor, then
// the worker).
struct Encoder {
  fs::path file;  // the partial file being written
  OutputPtr format;
  CodecContextPtr codec;
  AVStream* stream = nullptr;
  SwsPtr convert;
  FramePtr picture;
  PacketPtr packet;
  int width = 0;  // the encoded size, of the BGR buffers too
  int height = 0;
  std::int64_t next_pts = 0;

  // Throws std::runtime_error with the reason when `choice` cannot encode w x h at `rate`.
  Encoder(const Choice& choice, fs::path partial, int w, int h, AVRational rate)
      : file(std::move(partial)), width(w), height(h) {
    quiet_libav();
    const AVCodec* enc = avcodec_find_encoder_by_name(choice.encoder);
    if (enc == nullptr)
      throw std::runtime_error(std::string("this libavcodec has no encoder ") + choice.encoder);
    AVFormatContext* raw = nullptr;
    check_av(avformat_alloc_output_context2(&raw, nullptr, choice.muxer, file.c_str()),
             "avformat_alloc_output_context2");
    format.reset(raw);
    stream = avformat_new_stream(format.get(), nullptr);
    codec.reset(avcodec_alloc_context3(enc));
    picture.reset(av_frame_alloc());
    packet.reset(av_packet_alloc());
    if (stream == nullptr || !codec || !picture || !packet)
      throw std::runtime_error("out of memory");

    const bool jpeg = enc->id == AV_CODEC_ID_MJPEG;
    AVCodecContext& c = *codec;
    c.width = w;
    c.height = h;
    c.pix_fmt = AV_PIX_FMT_YUV420P;
    c.time_base = av_inv_q(rate);
    c.framerate = rate;
    c.sample_aspect_ratio = AVRational{1, 1};
    // BT.601, as the conversion below; Motion-JPEG is full range by definition.
    c.colorspace = AVCOL_SPC_SMPTE170M;
    c.color_range = jpeg ? AVCOL_RANGE_JPEG : AVCOL_RANGE_MPEG;
    c.gop_size = static_cast<int>(std::max(1.0, std::round(av_q2d(rate) * kKeyframeSeconds)));
    if (format->oformat->flags & AVFMT_GLOBALHEADER) c.flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    AVDictionary* options = nullptr;
    if (enc->id == AV_CODEC_ID_H264) {
      c.thread_count = kX264Threads;
      av_dict_set(&options, "preset", kX264Preset, 0);
      av_dict_set(&options, "crf", kX264Crf, 0);
    } else {
      c.thread_count = 1;
      c.flags |= AV_CODEC_FLAG_QSCALE;
      c.global_quality = FF_QP2LAMBDA * (jpeg ? kMjpegQuantiser : kMpeg4Quantiser);
    }
    const int opened = avcodec_open2(&c, enc, &options);
    av_dict_free(&options);
    check_av(opened, "avcodec_open2");
    check_av(avcodec_parameters_from_context(stream->codecpar, &c),
             "avcodec_parameters_from_context");
    stream->time_base = c.time_base;
    stream->avg_frame_rate = rate;

    picture->format = c.pix_fmt;
    picture->width = w;
    picture->height = h;
    check_av(av_frame_get_buffer(picture.get(), 0), "av_frame_get_buffer");
    convert.reset(sws_getContext(w, h, AV_PIX_FMT_BGR24, w, h, AV_PIX_FMT_YUV420P, SWS_BILINEAR,
                                 nullptr, nullptr, nullptr));
    if (!convert) throw std::runtime_error("sws_getContext: no BGR to YUV 4:2:0 conversion");
    const int* bt601 = sws_getCoefficients(SWS_CS_ITU601);
    sws_setColorspaceDetails(convert.get(), bt601, 1, bt601, jpeg ? 1 : 0, 0, 1 << 16, 1 << 16);

    check_av(avio_open(&format->pb, file.c_str(), AVIO_FLAG_WRITE), "avio_open");
    AVDictionary* mux = nullptr;
    if (std::string(choice.muxer) == "mp4") av_dict_set(&mux, "movflags", "+faststart", 0);
    const int header = avformat_write_header(format.get(), &mux);
    av_dict_free(&mux);
    check_av(header, "avformat_write_header");
  }

  // Converts and encodes one width x height BGR frame, tightly packed.
  void encode(const std::uint8_t* bgr) {
    check_av(av_frame_make_writable(picture.get()), "av_frame_make_writable");
    const std::uint8_t* const src[1] = {bgr};
    const int stride[1] = {3 * width};
    sws_scale(convert.get(), src, stride, 0, height, picture->data, picture->linesize);
    picture->pts = next_pts++;
    send(picture.get());
  }

  // Drains the encoder and writes the trailer (with faststart, moves the index to the front).
  void finish() {
    send(nullptr);
    check_av(av_write_trailer(format.get()), "av_write_trailer");
    check_av(avio_closep(&format->pb), "avio_close");
  }

  void send(const AVFrame* f) {
    check_av(avcodec_send_frame(codec.get(), f), "avcodec_send_frame");
    for (;;) {
      const int got = avcodec_receive_packet(codec.get(), packet.get());
      if (got == AVERROR(EAGAIN) || got == AVERROR_EOF) return;
      check_av(got, "avcodec_receive_packet");
      av_packet_rescale_ts(packet.get(), codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      check_av(av_interleaved_write_frame(format.get(), packet.get()),
               "av_interleaved_write_frame");
    }
  }
};

void remove_quietly(const fs::path& p) {
  std::error_code ec;
  fs::remove(p, ec);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// VideoFile

struct VideoFile::Impl {
  fs::path path;
  int width = 0;
  int height = 0;
  int enc_width = 0;
  int enc_height = 0;
  double fps = 0.0;
  std::string fourcc;
  std::string backend;
  std::string muxer;
  std::string warning;
  std::int64_t frames = 0;
  bool closed = false;
  std::unique_ptr<Encoder> encoder;  // the worker's alone once it runs

  // The queue between write() and the worker: buffers of enc_width x enc_height BGR, black
  // outside the frame, move between `free` and `queued`.
  std::mutex mutex;
  std::condition_variable space, ready;
  std::vector<std::vector<std::uint8_t>> free;
  std::deque<std::vector<std::uint8_t>> queued;
  bool finish = false;   // close(): encode what is queued, then finish the file
  bool abandon = false;  // the destructor: stop now
  std::string error;     // the worker's failure; the partial file is gone
  std::thread worker;

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  // Also when a VideoFile is moved onto: whatever goes without close() leaves no file.
  ~Impl() {
    try {
      if (worker.joinable()) stop(true);
    } catch (...) {  // a destructor never throws
    }
  }

  fs::path partial() const { return fs::path(path.string() + ".partial"); }
  void warn(const std::string& w) { warning += (warning.empty() ? "" : "; ") + w; }

  void run() {
    std::int64_t encoded = 0;
    try {
      for (;;) {
        std::vector<std::uint8_t> buf;
        {
          std::unique_lock<std::mutex> lock(mutex);
          ready.wait(lock, [this] { return !queued.empty() || finish || abandon; });
          if (abandon) break;
          if (queued.empty()) {
            lock.unlock();
            encoder->finish();
            break;
          }
          buf = std::move(queued.front());
          queued.pop_front();
        }
        encoder->encode(buf.data());
        ++encoded;
        {
          std::lock_guard<std::mutex> lock(mutex);
          free.push_back(std::move(buf));
        }
        space.notify_one();
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mutex);
      error = "the encoder failed at frame " + std::to_string(encoded) + ": " + e.what();
      queued.clear();
    }
    bool keep = false;
    {
      std::lock_guard<std::mutex> lock(mutex);
      keep = error.empty() && !abandon;
    }
    if (!keep) {
      encoder.reset();  // closes the file before it goes
      remove_quietly(partial());
    }
    space.notify_all();
  }

  // Stops the worker; with `drop`, without finishing the file.
  void stop(bool drop) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      (drop ? abandon : finish) = true;
    }
    ready.notify_one();
    if (worker.joinable()) worker.join();
  }
};

VideoFile::VideoFile(fs::path file, int width, int height, double fps,
                     const std::string& first_choice)
    : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("video " + quoted(file) + ": size " + size_string(width, height) +
                                " is empty");
  }
  // The scene allows render.rate x render.playback_speed up to 240 within its rounding.
  if (!(fps > 0.0) || !(fps <= 240.0 + 1e-9)) {
    throw std::invalid_argument("video " + quoted(file) + ": fps " + std::to_string(fps) +
                                " is not in (0, 240]");
  }
  std::vector<Choice> choices(std::begin(kChoices), std::end(kChoices));
  const auto first = std::find_if(choices.begin(), choices.end(),
                                  [&](const Choice& c) { return first_choice == c.fourcc; });
  if (first == choices.end()) {
    throw std::invalid_argument("video " + quoted(file) + ": unknown codec '" + first_choice +
                                "' (avc1, mp4v, MJPG)");
  }
  const std::string large = too_large(*first, width, height);
  if (!large.empty()) throw std::invalid_argument("video " + quoted(file) + ": " + large);
  std::rotate(choices.begin(), first, first + 1);  // the first choice, then the others in order

  Impl& m = *impl_;
  m.width = width;
  m.height = height;
  m.fps = fps;
  if (file.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(file.parent_path(), ec);
    if (ec) {
      throw std::runtime_error("cannot create video " + quoted(file) + ": cannot create folder " +
                               quoted(file.parent_path()) + ": " + ec.message());
    }
  }
  // 1/65535 is as fine as MPEG-4 part 2's time base goes; 0.5, 2.5 or 29.97 come out exact.
  const AVRational rate = av_d2q(fps, 65535);
  std::string tried;
  for (const Choice& c : choices) {
    fs::path p = file;
    p.replace_extension(c.ext);
    const int ew = encoded_side(c, width);
    const int eh = encoded_side(c, height);
    const fs::path partial(p.string() + ".partial");
    std::string reason = too_large(c, width, height);
    std::error_code ec;
    const auto st = fs::symlink_status(p, ec);
    if (fs::exists(st) && !fs::is_regular_file(st))
      reason = quoted(p) + " exists and is not a file";
    if (reason.empty()) {
      try {
        m.encoder = std::make_unique<Encoder>(c, partial, ew, eh, rate);
      } catch (const std::exception& e) {
        reason = e.what();
        m.encoder.reset();
        remove_quietly(partial);
      }
    }
    if (m.encoder) {
      m.path = p;
      m.fourcc = c.fourcc;
      m.muxer = c.muxer;
      m.backend = m.encoder->codec->codec->name;
      m.enc_width = ew;
      m.enc_height = eh;
      const std::size_t bytes = static_cast<std::size_t>(ew) * static_cast<std::size_t>(eh) * 3;
      const std::size_t n = std::clamp<std::size_t>(kQueueBytes / bytes, 1, kQueueFrames);
      m.free.assign(n, std::vector<std::uint8_t>(bytes, 0));
      if (!tried.empty()) m.warn(tried + "; using " + c.fourcc + " in " + p.string());
      m.worker = std::thread([&m] { m.run(); });
      return;
    }
    tried += std::string(tried.empty() ? "" : "; ") + c.fourcc + " in " + c.ext + " failed (" +
             reason + ")";
  }
  throw std::runtime_error("cannot open video " + quoted(file) + ": " + tried);
}

VideoFile::~VideoFile() = default;

VideoFile::VideoFile(VideoFile&&) noexcept = default;
VideoFile& VideoFile::operator=(VideoFile&&) noexcept = default;

void VideoFile::write(const BgrImage& frame) {
  Impl& m = *impl_;
  const std::string what =
      "cannot write frame " + std::to_string(m.frames) + " to video " + quoted(m.path) + ": ";
  if (m.closed) throw std::runtime_error(what + "it is closed");
  const std::string problem = frame_problem(frame, m.width, m.height);
  if (!problem.empty()) throw std::runtime_error(what + problem);
  std::vector<std::uint8_t> buf;
  {
    std::unique_lock<std::mutex> lock(m.mutex);
    m.space.wait(lock, [&m] { return !m.free.empty() || !m.error.empty(); });
    if (!m.error.empty()) throw std::runtime_error(what + m.error);
    buf = std::move(m.free.back());
    m.free.pop_back();
  }
  const std::size_t row = static_cast<std::size_t>(m.width) * 3;
  if (m.enc_width == m.width) {
    std::copy(frame.pixels.begin(), frame.pixels.end(), buf.begin());
  } else {
    const std::size_t enc_row = static_cast<std::size_t>(m.enc_width) * 3;
    for (int y = 0; y < m.height; ++y) {
      const auto src = frame.pixels.begin() + static_cast<std::ptrdiff_t>(y * row);
      std::copy(src, src + static_cast<std::ptrdiff_t>(row),
                buf.begin() + static_cast<std::ptrdiff_t>(y * enc_row));
    }
  }
  {
    std::lock_guard<std::mutex> lock(m.mutex);
    m.queued.push_back(std::move(buf));
  }
  m.ready.notify_one();
  ++m.frames;
}

void VideoFile::close() {
  Impl& m = *impl_;
  if (m.closed) return;
  m.closed = true;
  m.stop(false);
  if (!m.error.empty())
    throw std::runtime_error("cannot finish video " + quoted(m.path) + ": " + m.error);
  const fs::path partial = m.partial();
  if (m.frames == 0) {
    m.warn("no frames written to " + m.path.string() + ": not verified");
  } else {
    try {
      const InputPtr in = open_input(partial, m.muxer.c_str());
      // The container's size is not always in its header (mp4v's is in the stream).
      check_av(avformat_find_stream_info(in.get(), nullptr), "avformat_find_stream_info");
      if (in->nb_streams != 1)
        throw std::runtime_error(std::to_string(in->nb_streams) + " streams");
      const AVStream& st = *in->streams[0];
      const std::int64_t n = st.nb_frames;
      if (n <= 0 || std::llabs(n - m.frames) > 1) {
        m.warn(m.path.string() + " reports " + std::to_string(n) + " frames, " +
               std::to_string(m.frames) + " were written");
      }
      const int rw = st.codecpar->width;
      const int rh = st.codecpar->height;
      if (rw != m.enc_width || rh != m.enc_height) {
        m.warn(m.path.string() + " reports frame size " + size_string(rw, rh) + ", " +
               size_string(m.enc_width, m.enc_height) + " was written");
      }
    } catch (const std::exception& e) {
      remove_quietly(partial);
      throw std::runtime_error("video " + quoted(m.path) + " does not re-open after writing " +
                               std::to_string(m.frames) + " frames: " + e.what());
    }
  }
  std::error_code ec;
  fs::rename(partial, m.path, ec);
  if (ec) {
    remove_quietly(partial);
    throw std::runtime_error("cannot finish video " + quoted(m.path) + ": cannot rename " +
                             quoted(partial) + " to it: " + ec.message());
  }
}

std::int64_t VideoFile::frames() const { return impl_->frames; }
const fs::path& VideoFile::path() const { return impl_->path; }
std::string VideoFile::codec() const { return impl_->fourcc; }
std::string VideoFile::backend() const { return impl_->backend; }
int VideoFile::width() const { return impl_->width; }
int VideoFile::height() const { return impl_->height; }
int VideoFile::encoded_width() const { return impl_->enc_width; }
int VideoFile::encoded_height() const { return impl_->enc_height; }
double VideoFile::fps() const { return impl_->fps; }
const std::string& VideoFile::warning() const { return impl_->warning; }
bool VideoFile::closed() const { return impl_->closed; }

std::int64_t count_video_frames(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw std::runtime_error("cannot open video " + quoted(file) + ": no such file");
  InputPtr in;
  CodecContextPtr dec;
  int index = -1;
  try {
    in = open_input(file, nullptr);
    check_av(avformat_find_stream_info(in.get(), nullptr), "avformat_find_stream_info");
    const AVCodec* codec = nullptr;
    index = av_find_best_stream(in.get(), AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
    check_av(index, "av_find_best_stream");
    dec.reset(avcodec_alloc_context3(codec));
    if (!dec) throw std::runtime_error("out of memory");
    check_av(avcodec_parameters_to_context(dec.get(), in->streams[index]->codecpar),
             "avcodec_parameters_to_context");
    check_av(avcodec_open2(dec.get(), codec, nullptr), "avcodec_open2");
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot open video " + quoted(file) + ": " + e.what());
  }
  const PacketPtr packet(av_packet_alloc());
  const FramePtr picture(av_frame_alloc());
  std::int64_t n = 0;
  try {
    if (!packet || !picture) throw std::runtime_error("out of memory");
    auto receive = [&] {
      for (;;) {
        const int got = avcodec_receive_frame(dec.get(), picture.get());
        if (got == AVERROR(EAGAIN) || got == AVERROR_EOF) return;
        check_av(got, "avcodec_receive_frame");
        ++n;
      }
    };
    for (;;) {
      const int read = av_read_frame(in.get(), packet.get());
      if (read == AVERROR_EOF) break;
      check_av(read, "av_read_frame");
      const int sent =
          packet->stream_index == index ? avcodec_send_packet(dec.get(), packet.get()) : 0;
      av_packet_unref(packet.get());
      check_av(sent, "avcodec_send_packet");
      receive();
    }
    check_av(avcodec_send_packet(dec.get(), nullptr), "avcodec_send_packet");
    receive();
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot read video " + quoted(file) + " after " + std::to_string(n) +
                             " frames: " + e.what());
  }
  return n;
}

}  // namespace covsim
