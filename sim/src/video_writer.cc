#include "pathwarp/sim/video_writer.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>

#include "pathwarp/output_file.h"

namespace pathwarp {
namespace {

std::string AvError(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, buf, sizeof(buf));
  return buf;
}

// FFmpeg's process-wide log level lowered to errors for the object's
// lifetime: the first of the objects alive saves the level it finds, the
// last restores it, so writers and probes on several threads may overlap
class ScopedQuietAvLog {
 public:
  ScopedQuietAvLog() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (holders_++ == 0) {
      previous_ = av_log_get_level();
      av_log_set_level(AV_LOG_ERROR);
    }
  }
  ~ScopedQuietAvLog() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (--holders_ == 0) av_log_set_level(previous_);
  }
  ScopedQuietAvLog(const ScopedQuietAvLog&) = delete;
  ScopedQuietAvLog& operator=(const ScopedQuietAvLog&) = delete;

 private:
  static inline std::mutex mutex_;
  static inline int holders_ = 0;   // objects alive
  static inline int previous_ = 0;  // the level the first one found
};

// the requested encoder, or the best available one for MP4
const AVCodec* FindEncoder(const std::string& name) {
  if (!name.empty()) return avcodec_find_encoder_by_name(name.c_str());
  if (const AVCodec* c = avcodec_find_encoder_by_name("libx264")) return c;
  if (const AVCodec* c = avcodec_find_encoder(AV_CODEC_ID_H264)) return c;
  return avcodec_find_encoder(AV_CODEC_ID_MPEG4);
}

}  // namespace

std::string ValidateVideoSize(int width, int height) {
  for (const auto& [name, value] :
       {std::pair<const char*, int>{"width", width}, {"height", height}}) {
    if (value < 16 || value > 4096 || value % 2 != 0) {
      return std::string(name) + ": expected an even number of pixels in 16..4096, got " +
             std::to_string(value);
    }
  }
  return "";
}

bool VideoOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (std::string e = ValidateVideoSize(width, height); !e.empty()) return fail(e);
  if (fps < 1 || fps > 240) return fail("fps: expected 1..240, got " + std::to_string(fps));
  if (crf < 0 || crf > 51) return fail("crf: expected 0..51, got " + std::to_string(crf));
  if (error) error->clear();
  return true;
}

struct VideoWriter::Impl {
  ScopedQuietAvLog quiet;  // for the writer's lifetime (the first member: freed last)
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* sws = nullptr;
  // the temporary file, removed if the process is interrupted
  std::unique_ptr<TemporaryFileGuard> temporary;

  ~Impl() {
    sws_freeContext(sws);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format) {
      if (format->pb) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }

  // the MP4 muxer for `tmp_path` (whatever its name), its stream, and the
  // encoder, frame and packet for `encoder`
  void Allocate(const std::string& path, const std::string& tmp_path, const AVCodec* encoder) {
    const int rc = avformat_alloc_output_context2(&format, nullptr, "mp4", tmp_path.c_str());
    if (rc < 0 || !format) {
      throw std::runtime_error("video '" + path + "': cannot set up the MP4 muxer: " + AvError(rc));
    }
    stream = avformat_new_stream(format, nullptr);
    codec = avcodec_alloc_context3(encoder);
    frame = av_frame_alloc();
    packet = av_packet_alloc();
    if (!stream || !codec || !frame || !packet) {
      throw std::runtime_error("video '" + path + "': out of memory");
    }
  }

  // encoder: yuv420p, BT.709 limited range, a key frame every 2 s; opened,
  // and its parameters copied to the stream
  void OpenEncoder(const std::string& path, const VideoOptions& opt, const AVCodec* encoder,
                   const std::string& codec_name) {
    AVCodecContext* c = codec;
    c->width = opt.width;
    c->height = opt.height;
    c->time_base = AVRational{1, opt.fps};
    c->framerate = AVRational{opt.fps, 1};
    c->pix_fmt = AV_PIX_FMT_YUV420P;
    c->gop_size = 2 * opt.fps;
    c->color_range = AVCOL_RANGE_MPEG;
    c->color_primaries = AVCOL_PRI_BT709;
    c->color_trc = AVCOL_TRC_BT709;
    c->colorspace = AVCOL_SPC_BT709;
    if (codec_name == "libx264") {
      av_opt_set(c->priv_data, "preset", opt.preset.c_str(), 0);
      av_opt_set_int(c->priv_data, "crf", opt.crf, 0);
    } else {
      // no constant-quality mode assumed: about 0.2 bit per pixel
      c->bit_rate = static_cast<int64_t>(0.2 * opt.width * opt.height * opt.fps);
    }
    if (format->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    int rc = avcodec_open2(c, encoder, nullptr);
    if (rc < 0) {
      throw std::runtime_error("video '" + path + "': cannot open encoder " + codec_name + ": " +
                               AvError(rc));
    }
    rc = avcodec_parameters_from_context(stream->codecpar, c);
    if (rc < 0) throw std::runtime_error("video '" + path + "': " + AvError(rc));
    stream->time_base = c->time_base;
    stream->avg_frame_rate = c->framerate;
  }

  // closes and removes the temporary file after a failure past its header
  void Abandon(const std::string& tmp_path) {
    avio_closep(&format->pb);
    std::remove(tmp_path.c_str());
  }

  // opens the temporary file and writes the MP4 header
  void OpenFile(const std::string& path, const std::string& tmp_path) {
    int rc = avio_open(&format->pb, tmp_path.c_str(), AVIO_FLAG_WRITE);
    if (rc < 0) {
      throw OutputError("cannot open video file '" + path + "' for writing: " + AvError(rc));
    }
    rc = avformat_write_header(format, nullptr);
    if (rc < 0) {
      Abandon(tmp_path);
      throw std::runtime_error("video '" + path + "': cannot write the MP4 header: " + AvError(rc));
    }
  }

  // the frame's buffer, and the conversion from full-range RGB to BT.709
  // limited-range YUV
  void SetUpFrames(const std::string& path, const std::string& tmp_path, const VideoOptions& opt) {
    frame->format = codec->pix_fmt;
    frame->width = codec->width;
    frame->height = codec->height;
    const int rc = av_frame_get_buffer(frame, 0);
    if (rc < 0) {
      Abandon(tmp_path);
      throw std::runtime_error("video '" + path + "': " + AvError(rc));
    }
    sws = sws_getContext(opt.width, opt.height, AV_PIX_FMT_RGB24, opt.width, opt.height,
                         AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr);
    if (!sws) {
      Abandon(tmp_path);
      throw std::runtime_error("video '" + path + "': cannot set up RGB to YUV conversion");
    }
    const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
    sws_setColorspaceDetails(sws, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);
  }
};

VideoWriter::VideoWriter(const std::string& path, const VideoOptions& opt)
    : path_(path), opt_(opt), impl_(std::make_unique<Impl>()) {
  std::string error;
  if (!opt.IsValid(&error)) throw std::invalid_argument("video options: " + error);
  const AVCodec* encoder = FindEncoder(opt.codec);
  if (!encoder) {
    throw std::invalid_argument("video: encoder '" + (opt.codec.empty() ? "h264" : opt.codec) +
                                "' is not available in this FFmpeg build");
  }
  codec_name_ = encoder->name;
  tmp_path_ = path + ".tmp" + std::to_string(getpid());
  impl_->temporary = std::make_unique<TemporaryFileGuard>(tmp_path_);
  // like every other output, the folder is created on demand
  if (const std::filesystem::path parent = std::filesystem::path(path).parent_path();
      !parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
  }
  impl_->Allocate(path, tmp_path_, encoder);
  impl_->OpenEncoder(path, opt, encoder, codec_name_);
  impl_->OpenFile(path, tmp_path_);
  impl_->SetUpFrames(path, tmp_path_, opt);
}

VideoWriter::~VideoWriter() {
  if (closed_) return;
  // abandoned: discard the partial file
  if (impl_->format && impl_->format->pb) avio_closep(&impl_->format->pb);
  std::remove(tmp_path_.c_str());
}

void VideoWriter::Encode(bool flush) {
  Impl& s = *impl_;
  int rc = avcodec_send_frame(s.codec, flush ? nullptr : s.frame);
  if (rc < 0) throw std::runtime_error("video '" + path_ + "': encoding failed: " + AvError(rc));
  for (;;) {
    rc = avcodec_receive_packet(s.codec, s.packet);
    if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return;
    if (rc < 0) throw std::runtime_error("video '" + path_ + "': encoding failed: " + AvError(rc));
    av_packet_rescale_ts(s.packet, s.codec->time_base, s.stream->time_base);
    s.packet->stream_index = s.stream->index;
    rc = av_interleaved_write_frame(s.format, s.packet);
    if (rc < 0) {
      throw OutputError("video '" + path_ + "': cannot write: " + AvError(rc));
    }
  }
}

void VideoWriter::AddFrame(std::span<const unsigned char> rgb) {
  if (closed_) throw std::runtime_error("video '" + path_ + "': AddFrame after Close");
  const size_t expected = static_cast<size_t>(opt_.width) * opt_.height * 3;
  if (rgb.size() != expected) {
    throw std::invalid_argument("video '" + path_ + "': expected a frame of " +
                                std::to_string(expected) + " bytes (" + std::to_string(opt_.width) +
                                "x" + std::to_string(opt_.height) + " RGB), got " +
                                std::to_string(rgb.size()));
  }
  Impl& s = *impl_;
  int rc = av_frame_make_writable(s.frame);
  if (rc < 0) throw std::runtime_error("video '" + path_ + "': " + AvError(rc));
  const uint8_t* src[1] = {rgb.data()};
  const int src_stride[1] = {opt_.width * 3};
  sws_scale(s.sws, src, src_stride, 0, opt_.height, s.frame->data, s.frame->linesize);
  s.frame->pts = frames_;
  Encode(false);
  ++frames_;
}

void VideoWriter::Close() {
  if (closed_) return;
  Impl& s = *impl_;
  Encode(true);
  int rc = av_write_trailer(s.format);
  if (rc < 0) {
    throw std::runtime_error("video '" + path_ + "': cannot finish the file: " + AvError(rc));
  }
  rc = avio_closep(&s.format->pb);
  if (rc < 0) throw std::runtime_error("video '" + path_ + "': cannot close: " + AvError(rc));
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    throw OutputError("video '" + path_ +
                      "': cannot rename the finished file into place: " + std::strerror(errno));
  }
  closed_ = true;
}

namespace {

// the first video stream of a file, decoded frame by frame
class VideoDecoder {
 public:
  explicit VideoDecoder(const std::string& path) : path_(path) {}
  ~VideoDecoder() {
    sws_freeContext(sws_);
    av_frame_free(&frame_);
    av_packet_free(&packet_);
    avcodec_free_context(&codec_);
    avformat_close_input(&format_);
  }
  VideoDecoder(const VideoDecoder&) = delete;
  VideoDecoder& operator=(const VideoDecoder&) = delete;

  // "cannot read video 'path': what[: FFmpeg's message for rc < 0]"
  std::runtime_error Error(const std::string& what, int rc) const {
    return std::runtime_error("cannot read video '" + path_ + "': " + what +
                              (rc < 0 ? ": " + AvError(rc) : std::string()));
  }

  // opens the file and the decoder of its best video stream
  void Open() {
    int rc = avformat_open_input(&format_, path_.c_str(), nullptr, nullptr);
    if (rc < 0) throw Error("cannot open", rc);
    rc = avformat_find_stream_info(format_, nullptr);
    if (rc < 0) throw Error("no stream information", rc);
    index_ = av_find_best_stream(format_, AVMEDIA_TYPE_VIDEO, -1, -1, &decoder_, 0);
    if (index_ < 0 || !decoder_) throw Error("no decodable video stream", index_);
    codec_ = avcodec_alloc_context3(decoder_);
    packet_ = av_packet_alloc();
    frame_ = av_frame_alloc();
    if (!codec_ || !packet_ || !frame_) throw Error("out of memory", 0);
    rc = avcodec_parameters_to_context(codec_, format_->streams[index_]->codecpar);
    if (rc < 0) throw Error("bad codec parameters", rc);
    rc = avcodec_open2(codec_, decoder_, nullptr);
    if (rc < 0) throw Error("cannot open decoder", rc);
  }

  // what the container and stream say (after Open)
  VideoInfo StreamInfo() const {
    VideoInfo info;
    info.codec = decoder_->name;
    info.fps = av_q2d(format_->streams[index_]->avg_frame_rate);
    if (format_->duration != AV_NOPTS_VALUE) {
      info.duration_s = static_cast<double>(format_->duration) / AV_TIME_BASE;
    }
    return info;
  }

  // decodes every frame of the stream, counting them into *info
  void DecodeAll(VideoInfo* info, std::vector<std::vector<unsigned char>>* rgb_frames) {
    int rc = 0;
    while ((rc = av_read_frame(format_, packet_)) >= 0) {
      if (packet_->stream_index == index_) {
        const int r = avcodec_send_packet(codec_, packet_);
        av_packet_unref(packet_);
        if (r < 0) throw Error("decoding failed", r);
        Drain(info, rgb_frames);
      } else {
        av_packet_unref(packet_);
      }
    }
    if (rc != AVERROR_EOF) throw Error("read error", rc);
    avcodec_send_packet(codec_, nullptr);
    Drain(info, rgb_frames);
  }

 private:
  // the frames the decoder has ready
  void Drain(VideoInfo* info, std::vector<std::vector<unsigned char>>* rgb_frames) {
    for (;;) {
      const int r = avcodec_receive_frame(codec_, frame_);
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      if (r < 0) throw Error("decoding failed", r);
      info->width = frame_->width;
      info->height = frame_->height;
      const char* name = av_get_pix_fmt_name(static_cast<AVPixelFormat>(frame_->format));
      info->pixel_format = name ? name : "";
      ++info->frames;
      if (rgb_frames) rgb_frames->push_back(ToRgb(frame_));
      av_frame_unref(frame_);
    }
  }

  // back to RGB with the encoder's BT.709 limited-range coefficients
  std::vector<unsigned char> ToRgb(const AVFrame* f) {
    sws_ = sws_getCachedContext(sws_, f->width, f->height, static_cast<AVPixelFormat>(f->format),
                                f->width, f->height, AV_PIX_FMT_RGB24, SWS_BICUBIC, nullptr,
                                nullptr, nullptr);
    if (!sws_) throw Error("cannot convert the frames to RGB", 0);
    const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
    sws_setColorspaceDetails(sws_, bt709, 0, bt709, 1, 0, 1 << 16, 1 << 16);
    std::vector<unsigned char> rgb(static_cast<size_t>(f->width) * f->height * 3);
    uint8_t* dst[1] = {rgb.data()};
    const int dst_stride[1] = {3 * f->width};
    sws_scale(sws_, f->data, f->linesize, 0, f->height, dst, dst_stride);
    return rgb;
  }

  std::string path_;
  AVFormatContext* format_ = nullptr;
  const AVCodec* decoder_ = nullptr;
  int index_ = -1;  // of the video stream
  AVCodecContext* codec_ = nullptr;
  AVPacket* packet_ = nullptr;
  AVFrame* frame_ = nullptr;
  SwsContext* sws_ = nullptr;
};

}  // namespace

VideoInfo ProbeVideo(const std::string& path, std::vector<std::vector<unsigned char>>* rgb_frames) {
  const ScopedQuietAvLog quiet;
  VideoDecoder decoder(path);
  decoder.Open();
  VideoInfo info = decoder.StreamInfo();
  if (rgb_frames) rgb_frames->clear();
  decoder.DecodeAll(&info, rgb_frames);
  return info;
}

}  // namespace pathwarp
