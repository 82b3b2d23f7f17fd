// MP4 video through the FFmpeg libraries (libavformat, libavcodec,
// libswscale): RGB frames in, H.264 (yuv420p, BT.709) out.
#ifndef PATHWARP_SIM_VIDEO_WRITER_H_
#define PATHWARP_SIM_VIDEO_WRITER_H_

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace pathwarp {

// "" when width x height is a valid H.264 frame size (even, 16..4096 pixels
// each), otherwise "width: expected ..." or "height: expected ...".
std::string ValidateVideoSize(int width, int height);

struct VideoOptions {
  int width = 640;  // pixels, even (4:2:0 chroma), 16..4096
  int height = 480;
  int fps = 30;  // 1..240
  // encoder: "" picks libx264, then any other H.264 encoder, then mpeg4
  std::string codec;
  int crf = 20;                     // libx264 constant rate factor, 0..51 (lower: better)
  std::string preset = "veryfast";  // libx264 speed preset

  // True when usable; otherwise false and, when `error` is not null, a
  // message naming the field, the allowed values and the value found.
  bool IsValid(std::string* error = nullptr) const;
};

// Writes an MP4 file frame by frame. The frames go to a temporary file
// beside `path`, renamed to `path` by Close(); destroying the writer without
// Close() (e.g. after an exception) removes the temporary file, so `path` is
// never left half-written. FFmpeg's process-wide log level is lowered to
// errors while any writer exists (or ProbeVideo runs) and then restored.
class VideoWriter {
 public:
  // Throws std::invalid_argument when `opt` is invalid or the encoder is not
  // available, std::runtime_error naming `path` when it cannot be opened for
  // writing.
  VideoWriter(const std::string& path, const VideoOptions& opt = {});
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Appends one frame: height x width x 3 bytes of RGB, top row first.
  // Throws std::invalid_argument on a wrong-sized buffer, std::runtime_error
  // on an encoding or write error (or after Close).
  void AddFrame(std::span<const unsigned char> rgb);

  // Flushes the encoder, finishes the file and renames it to `path`.
  // Throws std::runtime_error naming the file on failure (the temporary file
  // is removed). Calling it again does nothing.
  void Close();

  int frames_written() const { return frames_; }
  const std::string& codec_name() const { return codec_name_; }
  const std::string& path() const { return path_; }

 private:
  struct Impl;
  void Encode(bool flush);

  std::string path_;
  std::string tmp_path_;
  VideoOptions opt_;
  std::string codec_name_;
  int frames_ = 0;
  bool closed_ = false;
  std::unique_ptr<Impl> impl_;
};

// What a video file holds, found by decoding every frame with FFmpeg.
struct VideoInfo {
  int width = 0;
  int height = 0;
  int frames = 0;            // frames decoded
  double fps = 0;            // the stream's average frame rate
  double duration_s = 0;     // container duration
  std::string codec;         // decoder name, e.g. "h264"
  std::string pixel_format;  // e.g. "yuv420p"
};

// Opens and decodes the first video stream of `path`. When `rgb_frames` is
// not null it receives every decoded frame in order, converted back to 8-bit
// RGB (height x width x 3 bytes, top row first, as VideoWriter::AddFrame
// takes them). Throws std::runtime_error naming the file when it cannot be
// read or decoded. FFmpeg's log level is lowered to errors meanwhile, as for
// VideoWriter.
VideoInfo ProbeVideo(const std::string& path,
                     std::vector<std::vector<unsigned char>>* rgb_frames = nullptr);

}  // namespace pathwarp

#endif  // PATHWARP_SIM_VIDEO_WRITER_H_
