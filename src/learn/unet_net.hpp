// Sec. IV-B, the network: the paper's U-Net as a LibTorch module. PRIVATE to
// src/learn/ (it includes torch/torch.h): never include it from a header that
// other folders include.
//
// Input 1x56x56. Encoder: 4 down blocks, each two 3x3 conv + ReLU (padding 1,
// stride 1) then a 2x2 max-pool; w, 2w, 4w, 8w filters (paper w = 32:
// 32, 64, 128, 256). Decoder: 5 up blocks of two 3x3 conv + ReLU with
// 16w, 8w, 4w, 2w, w filters (paper: 512, 256, 128, 64, 32); the first is the
// bottleneck (at 3x3), each of the first four is followed by an upsampling
// whose output is concatenated with the symmetrical down block's second conv
// output. Output: 1x1 conv; forward() returns the logits and the sigmoid is
// applied by the caller (training uses BCE-with-logits, the numerically
// stable form of sigmoid + binary cross-entropy; same model).
//
// 56 -> 28 -> 14 -> 7 -> 3 does not invert with 2x steps (3 -> 6 != 7): each
// upsampling is nearest-neighbour to the skip's exact size. For the 28 -> 56,
// 14 -> 28, 7 -> 14 steps this is exactly the paper's 2x2 upsampling; for
// 3 -> 7 it is a nearest resampling (rows/cols 0,0,0,1,1,2,2).
#pragma once

#include <torch/torch.h>

namespace pushview::learn {

struct DoubleConvImpl : torch::nn::Module {
  DoubleConvImpl(int in, int out);
  torch::Tensor forward(torch::Tensor x);
  torch::nn::Conv2d c1{nullptr}, c2{nullptr};
};
TORCH_MODULE(DoubleConv);

struct UNetImpl : torch::nn::Module {
  explicit UNetImpl(int width);
  torch::Tensor forward(torch::Tensor x);  // [B,1,56,56] -> logits [B,1,56,56]
  int width;
  DoubleConv down1{nullptr}, down2{nullptr}, down3{nullptr}, down4{nullptr};
  DoubleConv up1{nullptr}, up2{nullptr}, up3{nullptr}, up4{nullptr}, up5{nullptr};
  torch::nn::Conv2d out{nullptr};
};
TORCH_MODULE(UNet);

// Kaiming-normal (ReLU) conv weights, zero biases.
void init_unet(UNet& net);

// Access to the module inside a UNetCompletion (train.cpp).
class UNetCompletion;
struct UNetAccess {
  static UNet& net(UNetCompletion& c);
  static std::unique_ptr<UNetCompletion> wrap(UNet net);
};

}  // namespace pushview::learn
