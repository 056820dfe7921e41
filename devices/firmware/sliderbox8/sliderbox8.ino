// sliderbox8: eight slide potentiometers -> puppeteer's framed binary serial protocol.
//
// Frame (see docs/serial-protocol.md): 0xA5, N, N x uint16 little-endian (0..1023),
// CRC-8/SMBUS (poly 0x07, init 0) of every byte from N to the last value byte.
// 115200 baud, 100 frames per second. Matching profile: devices/sliderbox8.toml.
//
// Wiring: each slider's ends to 5V and GND, its wiper to A0..A7 (Nano, Pro Mini).
// On an Uno, which has A0..A5 only, set CHANNELS to 6 (and channels = 6 in the profile).

const uint8_t SYNC = 0xA5;
const uint8_t CHANNELS = 8;
const uint8_t PINS[8] = {A0, A1, A2, A3, A4, A5, A6, A7};
const unsigned long FRAME_US = 10000;  // 100 frames per second
const int HYSTERESIS = 2;              // ADC steps a value must move before it changes

int held[8];
unsigned long nextFrame = 0;

uint8_t crc8(const uint8_t *data, uint8_t len) {
  uint8_t crc = 0;
  while (len--) {
    crc ^= *data++;
    for (uint8_t i = 0; i < 8; i++) {
      crc = (crc & 0x80) ? (uint8_t)((crc << 1) ^ 0x07) : (uint8_t)(crc << 1);
    }
  }
  return crc;
}

int readSlider(uint8_t pin) {
  // oversample 4 times: averages out ADC noise; the result stays 0..1023
  long sum = 0;
  for (uint8_t i = 0; i < 4; i++) sum += analogRead(pin);
  return (int)(sum / 4);
}

void setup() {
  Serial.begin(115200);
  for (uint8_t i = 0; i < CHANNELS; i++) held[i] = readSlider(PINS[i]);
}

void loop() {
  unsigned long now = micros();
  if ((long)(now - nextFrame) < 0) return;
  nextFrame = now + FRAME_US;

  uint8_t frame[3 + 2 * 8];
  frame[0] = SYNC;
  frame[1] = CHANNELS;
  for (uint8_t i = 0; i < CHANNELS; i++) {
    int value = readSlider(PINS[i]);
    // hysteresis, but always reach the ends so a slider at its stop reads exactly 0 or 1023
    if (abs(value - held[i]) > HYSTERESIS || value == 0 || value == 1023) held[i] = value;
    frame[2 + 2 * i] = (uint8_t)(held[i] & 0xFF);
    frame[3 + 2 * i] = (uint8_t)(held[i] >> 8);
  }
  uint8_t body = 1 + 2 * CHANNELS;
  frame[1 + body] = crc8(frame + 1, body);
  Serial.write(frame, 2 + body);
}
